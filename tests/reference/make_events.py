"""Reference values for events and impacts (issue 33), computed with SciPy,
independently of rudy:

* ``pendulum_wall``: a simple pendulum (``l q'' = -g sin q``, q from the
  downward vertical) released at rest at ``q0`` swings into a wall at
  ``q = q_wall`` and rebounds with Newton's restitution ``u+ = -e u-``
  (for one degree of freedom the contact's direction cancels). Integrated by
  ``scipy.integrate.solve_ivp`` (DOP853, rtol = atol = 1e-12) with a
  terminal event ``q - q_wall`` (direction -1), restarted after each impact;
  each impact's time and speeds before and after, and the state at the end.
* ``compass_gait``: Goswami et al.'s compass-gait walker (legs of length
  a + b with masses m at a from the foot, hip mass mH, slope gamma; angles
  from the slope's normal, the stance leg's from foot to hip, the swing
  leg's from hip to foot). The stance phase's equations from SymPy's
  LagrangesMethod on the two angles (the stance foot pinned); the heel
  strike by the angular-momentum closed form (the whole walker's about the
  new foot, the old stance leg's about the hip, conserved), then the legs
  swap; ``heel_strike`` is that map at one state; ``period_one`` the gait
  found by ``fsolve`` on the step-to-step map (``solve_ivp`` DOP853,
  rtol 1e-12, the strike ``phi1 + phi2`` rising, looked for after the
  first 0.05 s because it is zero at the step's start).

    python3 make_events.py > events.json

Floats are stored as their shortest round-trip text.
"""

import json
import math

import numpy as np
import scipy
import sympy
import sympy as sm
import sympy.physics.mechanics as me
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve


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


def compass_gait():
    mH, m, a, b, g, gamma = 10.0, 5.0, 0.5, 0.5, 9.81, math.radians(3.0)
    l = a + b
    # Stance phase: the stance foot pinned at the origin, angles from the slope normal.
    p1, p2 = me.dynamicsymbols("p1 p2")
    w1, w2 = me.dynamicsymbols("p1 p2", 1)
    t = me.dynamicsymbols._t
    d1 = sm.Matrix([sm.sin(p1), sm.cos(p1)])
    d2 = sm.Matrix([sm.sin(p2), sm.cos(p2)])
    H = l * d1
    P1 = a * d1
    P2 = H - b * d2
    T = sum(mass * (pt.diff(t).dot(pt.diff(t))) / 2 for mass, pt in [(mH, H), (m, P1), (m, P2)])
    gv = sm.Matrix([g * math.sin(gamma), -g * math.cos(gamma)])
    V = -sum(mass * gv.dot(pt) for mass, pt in [(mH, H), (m, P1), (m, P2)])
    L = T - V
    LM = me.LagrangesMethod(L, [p1, p2])
    LM.form_lagranges_equations()
    MM = LM.mass_matrix
    FF = LM.forcing
    u1, u2, q1, q2 = sm.symbols("u1 u2 q1 q2")
    subs = {w1: u1, w2: u2, p1: q1, p2: q2}
    Mf = sm.lambdify((q1, q2, u1, u2), MM.subs(subs))
    Ff = sm.lambdify((q1, q2, u1, u2), FF.subs(subs))

    def f(_, x):
        acc = np.linalg.solve(np.array(Mf(*x), float), np.array(Ff(*x), float).ravel())
        return [x[2], x[3], acc[0], acc[1]]

    def strike(t, x):
        return x[0] + x[1]
    strike.terminal = True
    strike.direction = 1

    def cross2(u, v):
        return u[0] * v[1] - u[1] * v[0]

    def impact(x):
        """Angular momentum of the whole about the new foot, and of the old
        stance leg about the hip, conserved; then the legs swap."""
        q1v, q2v, u1v, u2v = x
        e1 = np.array([math.sin(q1v), math.cos(q1v)])
        e2 = np.array([math.sin(q2v), math.cos(q2v)])
        de1 = np.array([math.cos(q1v), -math.sin(q1v)])
        de2 = np.array([math.cos(q2v), -math.sin(q2v)])
        H = l * e1
        F2 = H - l * e2
        # Before: the old foot fixed.
        vH = l * u1v * de1
        vP1 = a * u1v * de1
        vP2 = vH - b * u2v * de2
        pts = [(mH, H, vH), (m, a * e1, vP1), (m, H - b * e2, vP2)]
        L_foot = sum(mass * cross2(p - F2, v) for mass, p, v in pts)
        L_leg = m * cross2(a * e1 - H, vP1)  # old stance leg's mass about the hip
        # After: unknowns W1 (new stance = old swing, angle q2 as seen from the
        # new foot, leg from new foot to hip = e2) and W2 (new swing = old stance,
        # from hip to its foot -e1). Linear in (W1, W2): solve from two unit cases.
        def after(W1, W2):
            vH_ = l * W1 * de2
            vP1_ = vH_ - b * W2 * de1   # old stance leg's mass, b from the hip
            vP2_ = a * W1 * de2         # the new stance leg's mass, a from the new foot
            pts_ = [(mH, H, vH_), (m, a * e1, vP1_), (m, F2 + a * e2, vP2_)]
            return np.array([sum(mass * cross2(p - F2, v) for mass, p, v in pts_), m * cross2(a * e1 - H, vP1_)])
        A = np.column_stack([after(1, 0), after(0, 1)])
        W = np.linalg.solve(A, np.array([L_foot, L_leg]))
        return np.array([q2v, q1v, W[0], W[1]])

    def step(x0):
        # The legs are symmetric at the step's start (the strike's function is
        # zero there): the first 0.05 s without the event, then with it.
        first = solve_ivp(f, (0, 0.05), x0, method="DOP853", rtol=1e-12, atol=1e-12)
        sol = solve_ivp(f, (0.05, 5), first.y[:, -1], method="DOP853", rtol=1e-12, atol=1e-12, events=strike)
        assert sol.status == 1, sol.message
        xe = sol.y_events[0][0]
        return sol.t_events[0][0], xe, impact(xe)

    def residual(z):
        alpha, u1v, u2v = z
        _, _, x1 = step([-alpha, alpha, u1v, u2v])
        return [x1[1] - alpha, x1[2] - u1v, x1[3] - u2v]

    z = fsolve(residual, (0.25, 1.0, 0.5), xtol=1e-13)
    t_step, before, after = step([-z[0], z[0], z[1], z[2]])
    pre = [0.25, -0.25, 1.1, -0.4]
    return {
        "constants": {"mH": mH, "m": m, "a": a, "b": b, "g": g, "gamma": repr(gamma)},
        "heel_strike": {"before": [repr(float(v)) for v in pre], "after": [repr(float(v)) for v in impact(pre)]},
        "period_one": {
            "alpha": repr(float(z[0])),
            "w1": repr(float(z[1])),
            "w2": repr(float(z[2])),
            "step_time": repr(float(t_step)),
            "residual": repr(float(np.max(np.abs(residual(z))))),
        },
    }


print(
    json.dumps(
        {
            "provenance": f"tests/reference/make_events.py, SciPy {scipy.__version__}, NumPy {np.__version__}, SymPy {sympy.__version__}",
            "pendulum_wall": pendulum_wall(),
            "compass_gait": compass_gait(),
        },
        indent=1,
    )
)
