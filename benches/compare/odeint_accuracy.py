"""Accuracy of PyDy's default `System.integrate()` (scipy odeint, rtol = atol =
1.49e-8) on the pydy.models runs of tests/reference/pydy/RESULTS.md, measured
against the same run at rtol = atol = 1e-13: the largest absolute state error
over the output times. rudy's simulate bench is then run at the tolerance
that gives the same error, for a same-accuracy comparison.

    $PY benches/compare/odeint_accuracy.py   # PY: a Python with pydy 0.9.4

It writes target/odeint_accuracy.json in the repository.
"""
import json
import os
import numpy as np
from scipy.integrate import odeint
from pydy.models import multi_mass_spring_damper, n_link_pendulum_on_cart

def setup(name):
    if name.startswith("mmsd"):
        n = int(name[4:])
        sys = multi_mass_spring_damper(n)
        consts = {s: (1.0 if str(s).startswith("m") else 10.0 if str(s).startswith("k") else 0.5) for s in sys.constants_symbols}
        x0 = [0.1] * n + [0.0] * n
    else:
        n = int(name[4:])
        sys = n_link_pendulum_on_cart(n, cart_force=True)
        consts = {s: (9.81 if str(s) == "g" else 1.0) for s in sys.constants_symbols}
        x0 = [0.0] + [-np.pi / 2 + 0.1] * n + [0.0] * (n + 1)
    sys.constants = consts
    sys.specifieds = {s: 0.0 for s in sys.specifieds_symbols}
    sys.initial_conditions = dict(zip(sys.states, x0))
    sys.times = np.linspace(0.0, 10.0, 1000)
    return sys

out = {}
for name in ["mmsd1", "mmsd10", "pend1", "pend3", "pend10"]:
    sys = setup(name)
    sys.generate_ode_function(generator="lambdify")
    default = sys.integrate()
    tight = sys.integrate(rtol=1e-13, atol=1e-13, mxstep=1000000)
    err = float(np.max(np.abs(default - tight)))
    out[name] = err
    print(name, "max abs error of the default run:", err)
target = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "target")
os.makedirs(target, exist_ok=True)
json.dump(out, open(os.path.join(target, "odeint_accuracy.json"), "w"), indent=1)
