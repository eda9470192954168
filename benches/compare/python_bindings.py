#!/usr/bin/env python
"""rudy's Python bindings against PyDy in one Python process (issue 22).

Needs a virtual environment with the rudy wheel, numpy, scipy, pydy==0.9.4,
sympy==1.14.0, cython and dask[distributed]:

    python3 -m venv target/venv-bench
    target/venv-bench/bin/pip install maturin numpy scipy pydy==0.9.4 sympy==1.14.0 cython setuptools "dask[distributed]"
    target/venv-bench/bin/maturin build --release --manifest-path python/Cargo.toml --out target/wheels
    target/venv-bench/bin/pip install target/wheels/rudy-*.whl
    target/venv-bench/bin/python benches/compare/python_bindings.py

Prints, per model (pend10, the chaos pendulum, the bicycle):
  * odeint with rudy's rhs and with PyDy's Cython rhs (generate_ode_function,
    generator="cython"), the same tolerances: wall time, rhs calls, per call;
  * the per-call cost of rudy's rhs from Python next to the same call of a
    Python function that does nothing (the interpreter's floor);
  * rudy's simulate (integrator in Rust) against PyDy's System.integrate
    (odeint on the Cython rhs, PyDy's defaults);
then simulate_batch's runs per second on 1 and 2 cores (RAYON_NUM_THREADS,
one process each) and the Dask sweep's overhead per task on a LocalCluster.
Medians of repeated runs; ratios are what to compare.
"""

import importlib.util
import os
import statistics
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import odeint

import rudy

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")


def builders():
    spec = importlib.util.spec_from_file_location("make_reference", os.path.join(ROOT, "tests", "reference", "make_reference.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def median_time(f, repeat=9):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def counted(f):
    calls = [0]

    def g(*args):
        calls[0] += 1
        return f(*args)

    return g, calls


def pydy_cython(kane, constants, specifieds):
    from pydy.codegen.ode_function_generators import generate_ode_function

    q = kane.q[:]
    u = kane.u[:]
    return generate_ode_function(kane.forcing_full, q, u, constants, mass_matrix=kane.mass_matrix_full,
                                 specifieds=specifieds or None, generator="cython")


def models():
    """(name, rudy class, PyDy Cython rhs, PyDy System, p array in PyDy's order, r, x0, times)."""
    import sympy as sm
    from pydy.models import n_link_pendulum_on_cart
    from pydy.system import System

    mr = builders()
    out = []

    # pend10: PyDy's own model, its constants in its order.
    sys10 = n_link_pendulum_on_cart(10, cart_force=True, joint_torques=False)
    consts = sorted(sys10.constants_symbols, key=str)
    names = [str(c) for c in consts]
    values = {n: (9.81 if n == "g" else 1.0 if n.startswith("m") else 0.5) for n in names}
    p_pydy = np.array([values[n] for n in names])
    spec = sorted(sys10.specifieds_symbols, key=str)
    f10 = pydy_cython(sys10.eom_method, consts, spec)
    x0 = np.zeros(22)
    x0[1:11] = 0.1
    times = np.linspace(0.0, 10.0, 101)
    sys10.constants = dict(zip(consts, p_pydy))
    sys10.specifieds = {spec[0]: 0.0}
    sys10.initial_conditions = dict(zip(sys10.states, x0))
    sys10.times = times
    sys10.generate_ode_function(generator="cython")
    p_rudy = np.array([values[n] for n in rudy.Pend10.constants])
    out.append(("pend10", rudy.Pend10, f10, sys10, p_pydy, p_rudy, np.array([0.0]), x0, times))

    # The chaos pendulum (seed 1.13), as the seed writes it.
    symbols, N, A, B, No, Ao, Bo, rod, plate, kane = mr.chaos_model()
    consts = symbols[4:]
    values = dict(mA=0.01, mB=0.1, lB=0.2, w=0.2, h=0.1, g=9.81)
    p = np.array([values[str(c)] for c in consts])
    fchaos = pydy_cython(kane, consts, [])
    x0 = np.array([np.radians(45.0), np.radians(0.5), 0.0, 0.0])
    schaos = System(kane, constants=dict(zip(consts, p)), initial_conditions=dict(zip(kane.q[:] + kane.u[:], x0)),
                    times=times)
    schaos.generate_ode_function(generator="cython")
    out.append(("chaos", rudy.ChaosPendulum, fchaos, schaos, p, np.array([values[n] for n in rudy.ChaosPendulum.constants]),
                None, x0, times))

    # The bicycle (seed 1.12), its seed initial state.
    kane, _, _ = mr.bicycle_kane()
    bench = dict(rf=0.35, rr=0.3, d1=0.9534570696121849, d2=0.2676445084476887, d3=0.03207142672761929,
                 l1=0.4707271515135145, l2=-0.47792881146460797, l3=-0.00597083392418685, l4=-0.3699518200282974,
                 g=9.81, mc=85.0, md=2.0, me=4.0, mf=3.0, ic11=7.178169776497895, ic22=11.0, ic33=4.821830223502103,
                 ic31=3.8225535938357873, id11=0.0603, id22=0.12, ie11=0.05841337700152972, ie22=0.06,
                 ie33=0.007586622998470264, ie31=0.009119225261946298, if11=0.1405, if22=0.28)
    free = (kane.mass_matrix_full.free_symbols | kane.forcing_full.free_symbols)
    consts = sorted([s for s in free if str(s) in bench], key=str)
    spec = sorted([s for s in kane.forcing_full.atoms(sm.Function) if str(s).startswith("T")], key=str)
    p = np.array([bench[str(c)] for c in consts])
    fbike = pydy_cython(kane, consts, spec)
    guess = [0.0, 0.0, 1e-8, np.radians(18.0), 0.5, -4.6 / bench["rr"], 0.0, 0.0, 0.0, 0.0]
    x0 = rudy.CarvalloWhipple.complete_state(guess, bench, [0.0, 0.0, 0.0])
    tb = np.linspace(0.0, 3.0, 31)
    sbike = System(kane, constants=dict(zip(consts, p)), specifieds={tuple(spec): np.zeros(3)},
                   initial_conditions=dict(zip(kane.q[:] + kane.u[:], x0)), times=tb)
    sbike.generate_ode_function(generator="cython")
    out.append(("bicycle", rudy.CarvalloWhipple, fbike, sbike, p, np.array([bench[n] for n in rudy.CarvalloWhipple.constants]),
                np.zeros(3), x0, tb))
    return out


def main():
    rows = []
    for name, model, fpydy, system, p_pydy, p_rudy, r, x0, times in models():
        tol = dict(rtol=1e-8, atol=1e-8)
        args_rudy = (p_rudy,) if r is None else (r, p_rudy)
        args_pydy = (p_pydy,) if r is None else (r, p_pydy)
        g_rudy, n_rudy = counted(model.rhs)
        odeint(g_rudy, x0, times, args=args_rudy, **tol)
        g_pydy, n_pydy = counted(fpydy)
        odeint(g_pydy, x0, times, args=args_pydy, **tol)
        t_rudy = median_time(lambda: odeint(model.rhs, x0, times, args=args_rudy, **tol))
        t_pydy = median_time(lambda: odeint(fpydy, x0, times, args=args_pydy, **tol))
        # One call, many times: rudy's rhs, PyDy's, and a Python no-op of the same signature.
        calls = 20000

        def noop(x, t, *a):
            return x

        per = {}
        for label, f, a in (("rudy", model.rhs, args_rudy), ("pydy", fpydy, args_pydy), ("noop", noop, args_rudy)):
            t0 = time.perf_counter()
            for _ in range(calls):
                f(x0, 0.0, *a)
            per[label] = (time.perf_counter() - t0) / calls
        # System.integrate's odeint tolerances (PyDy's defaults), rudy's
        # default method and DOP853.
        t_sim = median_time(lambda: model.simulate(x0, times, p_rudy, r, rtol=1.49012e-8, atol=1.49012e-8))
        t_853 = median_time(lambda: model.simulate(x0, times, p_rudy, r, method="dop853", rtol=1.49012e-8, atol=1.49012e-8))
        # Without the projection onto the constraints (PyDy does none).
        t_free = median_time(lambda: model.simulate(x0, times, p_rudy, r, method="dop853", rtol=1.49012e-8,
                                                    atol=1.49012e-8, project=False))
        t_sys = median_time(system.integrate, repeat=3)
        rows.append((name, t_rudy, n_rudy[0], t_pydy, n_pydy[0], per, t_sim, t_sys))
        print(f"{name}: odeint rudy {t_rudy * 1e3:.2f} ms ({n_rudy[0]} calls, {t_rudy / n_rudy[0] * 1e6:.2f} us/call), "
              f"odeint PyDy Cython {t_pydy * 1e3:.2f} ms ({n_pydy[0]} calls, {t_pydy / n_pydy[0] * 1e6:.2f} us/call), "
              f"ratio {t_pydy / t_rudy:.2f}x")
        print(f"  per call from Python: rudy {per['rudy'] * 1e6:.3f} us, PyDy Cython {per['pydy'] * 1e6:.3f} us, "
              f"Python no-op {per['noop'] * 1e6:.3f} us; rudy's overhead over the no-op {(per['rudy'] - per['noop']) * 1e6:.3f} us")
        print(f"  simulate (Rust) {t_sim * 1e3:.3f} ms (dop853 {t_853 * 1e3:.3f} ms, unprojected {t_free * 1e3:.3f} ms), "
              f"System.integrate (Cython) {t_sys * 1e3:.2f} ms: {t_sys / t_sim:.0f}x ({t_sys / t_853:.0f}x, {t_sys / t_free:.0f}x)")

    # simulate_batch on 1 and 2 cores, a process each (rayon's pool is global).
    code = ("import numpy as np, rudy, time\n"
            "p = dict(mA=0.01, mB=0.1, lB=0.2, w=0.2, h=0.1, g=9.81)\n"
            "rng = np.random.default_rng(1)\n"
            "x0s = np.column_stack([rng.uniform(-1, 1, 4000), rng.uniform(-1, 1, 4000), np.zeros(4000), np.zeros(4000)])\n"
            "times = np.linspace(0, 10, 101)\n"
            "rudy.ChaosPendulum.simulate_batch(x0s[:100], times, p)\n"
            "t0 = time.perf_counter(); rudy.ChaosPendulum.simulate_batch(x0s, times, p); t = time.perf_counter() - t0\n"
            "print(len(x0s) / t)\n")
    rates = {}
    for threads in (1, 2):
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
        samples = [float(subprocess.check_output([sys.executable, "-c", code], env=env)) for _ in range(3)]
        rates[threads] = statistics.median(samples)
    print(f"simulate_batch (chaos, 4000 runs of 10 s): {rates[1]:.0f} runs/s on 1 core, {rates[2]:.0f} on 2: "
          f"efficiency {rates[2] / (2 * rates[1]) * 100:.0f}%")

    # The Dask sweep's overhead per task.
    sys.path.insert(0, os.path.join(ROOT, "python", "examples"))
    import sweep
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None) as cluster, \
            Client(cluster) as client:
        x0s, ps = sweep.chaos_grid(40)
        times = np.linspace(0.0, 1.0, 11)
        sweep.sweep(client, "ChaosPendulum", x0s[:64], times, ps[:64], chunk=8)
        # The same runs in this process on both cores: what two workers could
        # at best do.
        t_batch = median_time(lambda: rudy.ChaosPendulum.simulate_batch(x0s, times, ps), repeat=5)
        for chunk in (400, 50, 10):
            tasks = len(x0s) // chunk
            t_dask = median_time(lambda: sweep.sweep(client, "ChaosPendulum", x0s, times, ps, chunk=chunk), repeat=3)
            print(f"Dask sweep, {len(x0s)} runs in {tasks} tasks: {t_dask * 1e3:.1f} ms against {t_batch * 1e3:.1f} ms "
                  f"for simulate_batch on both cores here: {(t_dask - t_batch) / tasks * 1e3:.2f} ms overhead per task")


if __name__ == "__main__":
    main()
