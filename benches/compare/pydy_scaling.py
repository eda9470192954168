#!/usr/bin/env python
"""PyDy/SymPy figures for the scale benchmarks (BENCHMARKS.md, "Scale"), by
the method of tests/reference/pydy/RESULTS.md, for the sizes RESULTS.md does
not have: derivation time (model construction through `kanes_equations`),
SymPy's operation count after a joint `cse` of `mass_matrix_full` and
`forcing_full`, and PyDy's Cython rhs per call.

    python3 -m venv target/venv-pydy
    target/venv-pydy/bin/pip install pydy==0.9.4 sympy==1.14.0 numpy scipy cython
    target/venv-pydy/bin/python benches/compare/pydy_scaling.py [family:n ...]

Each model runs in its own process with a 10 minute limit; one JSON line per
model on stdout (`"timeout": true` when SymPy did not finish).
"""

import json
import os
import subprocess
import sys
import time
import timeit

DEFAULT = ["pend:40", "chain:1", "chain:2", "chain:5", "chain:10", "chain:20",
           "mmsd:2", "mmsd:5", "mmsd:20", "mmsd:40", "pend:2", "pend:5"]


def chain(n):
    """rudy's `n_body_pendulum_relative!`, as the reference script builds it."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "reference"))
    from make_reference import nbody_kane
    kane, _, _, consts = nbody_kane(n)
    return kane, list(consts), [9.81, 1.0, 1.0, 0.05, 0.02, 0.05]


def one(spec):
    import numpy as np
    import sympy as sm
    from pydy.codegen.ode_function_generators import generate_ode_function
    family, n = spec.split(":")
    n = int(n)
    t0 = time.perf_counter()
    if family == "chain":
        kane, consts, values = chain(n)
    else:
        from pydy import models
        sys_ = (models.n_link_pendulum_on_cart(n, cart_force=True, joint_torques=False)
                if family == "pend" else models.multi_mass_spring_damper(n))
        kane = sys_.eom_method
        consts = sorted(sys_.constants_symbols, key=str)
        values = [9.81 if str(c) == "g" else 1.0 for c in consts]
    # For pydy.models this includes its final System(kane) (RESULTS.md
    # subtracts it; it is small).
    derivation = time.perf_counter() - t0
    mm, ff = kane.mass_matrix_full, kane.forcing_full
    t0 = time.perf_counter()
    repl, red = sm.cse([mm, ff])
    ops = sum(sm.count_ops(e, visual=False) for _, e in repl)
    for mat in red:
        ops += sum(sm.count_ops(e, visual=False) for e in mat)
    cse_s = time.perf_counter() - t0
    out = {"model": spec, "states": 2 * len(kane.q), "derivation_s": derivation,
           "ops_after_cse": int(ops), "cse_s": cse_s}
    try:
        extra = {}
        if family == "pend":
            import sympy.physics.mechanics as me
            extra["specifieds"] = [s for s in me.find_dynamicsymbols(ff) if s not in kane.q and s not in kane.u]
        t0 = time.perf_counter()
        rhs = generate_ode_function(ff, list(kane.q), list(kane.u), consts, mass_matrix=mm,
                                    generator="cython", **extra)
        out["cython_gen_s"] = time.perf_counter() - t0
        x = np.linspace(-0.3, 0.4, 2 * len(kane.q))
        p = np.array(values)
        args = (x, 0.0, np.zeros(len(extra.get("specifieds", []))), p) if extra else (x, 0.0, p)
        rhs(*args)
        number = 2000
        times = timeit.repeat(lambda: rhs(*args), number=number, repeat=7)
        out["cython_rhs_us"] = sorted(times)[3] / number * 1e6  # median of 7
    except Exception as e:  # a build that fails is reported, not fatal
        out["cython_error"] = repr(e)[:200]
    return out


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--one":
        print(json.dumps(one(sys.argv[2])), flush=True)
        return
    import importlib.metadata as md
    print(json.dumps({"versions": {k: md.version(k) for k in ("pydy", "sympy", "numpy", "cython")}}), flush=True)
    for spec in sys.argv[1:] or DEFAULT:
        try:
            r = subprocess.run([sys.executable, __file__, "--one", spec], capture_output=True, text=True, timeout=600)
            line = r.stdout.strip().splitlines()[-1] if r.stdout.strip() else json.dumps(
                {"model": spec, "error": r.stderr.strip()[-300:]})
        except subprocess.TimeoutExpired:
            line = json.dumps({"model": spec, "timeout": True})
        print(line, flush=True)


if __name__ == "__main__":
    main()
