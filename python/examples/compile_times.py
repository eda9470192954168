"""From SymPy expressions to a callable rhs: rudy.generate_ode_function
against PyDy 0.9.4's Cython and lambdify generators on the seed's chaos
pendulum and PyDy's 10-link pendulum on a cart, then the rhs per call and a
whole odeint run with each (BENCHMARKS.md). Run from the repository root:

    python python/examples/compile_times.py
"""

import os
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import odeint

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))
import rudy  # noqa: E402
from pydy.codegen.ode_function_generators import generate_ode_function as pydy_ode  # noqa: E402
from test_sympy_models import chaos_kane  # noqa: E402


def best(f, repeat=5, number=1000):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            f()
        times.append((time.perf_counter() - t) / number)
    return min(times)


def models():
    kane, q, u, c = chaos_kane()
    yield "chaos pendulum", (kane.forcing_full, q, u, c), dict(mass_matrix=kane.mass_matrix_full), 4, 6, 0
    from pydy import models as pm
    sys_ = pm.n_link_pendulum_on_cart(10, cart_force=True, joint_torques=False)
    k = sys_.eom_method
    yield ("pendulum on a cart, 10 links", (k.forcing_full, list(k.q), list(k.u), list(sys_.constants_symbols)),
           dict(mass_matrix=k.mass_matrix_full, specifieds=list(sys_.specifieds_symbols)), 22, 22, 1)


def main():
    rng = np.random.default_rng(0)
    for name, args, kwargs, n, np_, nr in models():
        print(f"== {name}")
        t = time.perf_counter()
        ours = rudy.generate_ode_function(*args, **kwargs)
        print(f"rudy.generate_ode_function: {1e3 * (time.perf_counter() - t):.1f} ms ({ours!r})")
        t = time.perf_counter()
        lam = pydy_ode(*args, **kwargs, generator="lambdify")
        print(f"PyDy lambdify: {1e3 * (time.perf_counter() - t):.1f} ms")
        with tempfile.TemporaryDirectory() as tmp:
            t = time.perf_counter()
            cy = pydy_ode(*args, **kwargs, generator="cython", tmp_dir=tmp)
            print(f"PyDy Cython (cold, its own folder): {time.perf_counter() - t:.1f} s")
        x = rng.uniform(-1, 1, n)
        p = rng.uniform(0.5, 1.5, np_)
        extra = (np.zeros(nr), p) if nr else (p,)
        for label, f in (("rudy", ours), ("PyDy Cython", cy), ("PyDy lambdify", lam)):
            print(f"rhs per call, {label}: {1e6 * best(lambda: f(x, 0.0, *extra)):.2f} us")
        times = np.linspace(0.0, 5.0, 501)
        x0 = np.zeros(n)
        x0[: n // 2] = 0.3
        for label, f in (("rudy", ours), ("PyDy Cython", cy)):
            run = best(lambda: odeint(f, x0, times, args=extra, rtol=1e-8, atol=1e-8), repeat=3, number=3)
            print(f"odeint 0-5 s, {label}: {1e3 * run:.1f} ms")
        run = best(lambda: ours.simulate(x0, times, extra[-1], *([extra[0]] if nr else []), rtol=1e-8, atol=1e-8),
                   repeat=3, number=3)
        print(f"rudy simulate (dopri5 in Rust) 0-5 s: {1e3 * run:.1f} ms")


if __name__ == "__main__":
    main()
