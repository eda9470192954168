"""Reference values for events and impacts (issue 33), computed with SciPy,
independently of rudy:

* ``pendulum_wall``: a simple pendulum (``l q'' = -g sin q``, q from the
  downward vertical) released at rest at ``q0`` swings into a wall at
  ``q = q_wall`` and rebounds with Newton's restitution ``u+ = -e u-``
  (for one degree of freedom the contact's direction cancels). Integrated by
  ``scipy.integrate.solve_ivp`` (DOP853, rtol = atol = 1e-12) with a
  terminal event ``q - q_wall`` (direction -1), restarted after each impact;
  each impact's time and speeds before and after, and the state at the end.
* ``compass_gait``: see ``compass_gait()`` below.

    python3 make_events.py > events.json

Floats are stored as their shortest round-trip text.
"""

import json
import math

import numpy as np
import scipy
from scipy.integrate import solve_ivp


def pendulum_wall():
    g, l, e, q0, q_wall, t_end = 9.81, 0.8, 0.6, 0.9, -0.3, 6.0

    def f(t, x):
        return [x[1], -g / l * math.sin(x[0])]

    def wall(t, x):
        return x[0] - q_wall

    wall.terminal = True
    wall.direction = -1
    t, x = 0.0, [q0, 0.0]
    impacts = []
    while t < t_end:
        sol = solve_ivp(f, (t, t_end), x, method="DOP853", rtol=1e-12, atol=1e-12, events=wall)
        if sol.status == 1 and len(sol.t_events[0]) > 0:
            te = float(sol.t_events[0][0])
            xe = sol.y_events[0][0]
            impacts.append({"t": repr(te), "u_before": repr(float(xe[1])), "u_after": repr(float(-e * xe[1]))})
            t, x = te, [q_wall, -e * float(xe[1])]
        else:
            t, x = t_end, [float(sol.y[0][-1]), float(sol.y[1][-1])]
    return {
        "constants": {"g": g, "l": l, "e": e},
        "q0": q0,
        "q_wall": q_wall,
        "t_end": t_end,
        "impacts": impacts,
        "final": [repr(x[0]), repr(x[1])],
    }


print(
    json.dumps(
        {
            "provenance": f"tests/reference/make_events.py, SciPy {scipy.__version__}, NumPy {np.__version__}",
            "pendulum_wall": pendulum_wall(),
        },
        indent=1,
    )
)
