#!/usr/bin/env python
"""PyDy baseline figures for two more models: Astrobee and the conical pendulum.

Measures, for the PyDy documentation models 1.11 (Astrobee) and 1.19 (three
link conical pendulum), the same figures as the main table of
``tests/reference/pydy/RESULTS.md``, with the methods that file describes
under "What each figure means":

* derivation s: from the first statement of the model construction (after
  imports) to the end of ``KanesMethod.kanes_equations``; median of 3 fresh
  processes.  (``kanes_eq s``, the time inside ``kanes_equations`` only, is
  recorded too.)
* rhs us: ``generate_ode_function`` called the way ``System`` calls it
  (min-mass-matrix form: ``kane.mass_matrix``, ``kane.forcing``, kinematic
  rhs from ``kindiffdict()``), with ``constants_arg_type='array'`` and
  ``specifieds_arg_type='array'`` (when there are specifieds), pydy
  defaults otherwise (cse=True); ``timeit`` of ``rhs(x, 0.0, r, p)`` /
  ``rhs(x, 0.0, p)`` at the simulation's initial state, batches of >= 0.2 s
  (``Timer.autorange``, then enlarged if a timed batch is shorter), 7
  repeats, median per process, then median over 3
  processes.  Generation time (``gen s``) is recorded too.
* ops: ``sympy.count_ops(visual=False)`` summed over the entries of
  ``kane.mass_matrix_full`` and ``kane.forcing_full``; after cse: one joint
  ``sympy.cse`` of all those entries, count_ops summed over the replacement
  right-hand sides plus the reduced expressions.

Constants and specifieds are ordered by name (as in the shared references and
in ``tests/reference/make_reference.py``).  The models are built by the
functions ``astrobee()`` and ``conical3()`` of
``tests/reference/make_reference.py`` (imported, not copied).  The end of
``kanes_equations`` is found by wrapping ``KanesMethod.kanes_equations``; in
the derivation processes the model function is stopped right there, so the
reference script's later work (e.g. Astrobee's linearization) is never timed.

Usage (from the repository root, with the PyDy venv)::

    target/venv-pydy/bin/python benches/compare/pydy_extra.py [--json OUT.json]

runs everything sequentially (per model: 3 derivation processes, then 3
bench processes) and prints a markdown table.  The machine is shared, so
the driver samples /proc while it runs: before each measurement process it
waits for a quiet 5 s window, and a process during which other programs
used more than max(0.2 s, 2 % of its wall time) of CPU is discarded and run
again (reported as "discarded ...").  Single steps::

    pydy_extra.py derive astrobee|conical3
    pydy_extra.py bench  astrobee|conical3
"""

import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REFDIR = os.path.normpath(os.path.join(HERE, "..", "..", "tests", "reference"))
MODELS = ("astrobee", "conical3")
N_PROC = 3
N_REPEAT = 7
MIN_BATCH_S = 0.2
MARK = "PYDY_EXTRA_RESULT "

# Initial states and parameters given in the task / the docs, by name.  The
# values from make_reference's doc dicts are checked against these.
DEG10 = 10.0 * 3.141592653589793 / 180.0
EXPECTED = {
    "astrobee": {
        "initial": {"x": 0.0, "y": 0.0, "z": 0.0, "q1": 0.0, "q2": 0.0,
                    "q3": 0.0, "u_x": 0.2, "u_y": 0.0, "u_z": 0.0,
                    "u_1": 0.0, "u_2": 0.0, "u_3": 0.5},
        "constants": {"I_x": 0.1083, "I_y": 0.1083, "I_z": 0.1083, "m": 7.0},
        "specifieds": {"Fmag_x": 0.0, "Fmag_y": 0.0, "Fmag_z": 0.0,
                       "Tmag_1": 0.0, "Tmag_2": 0.0, "Tmag_3": 0.0},
    },
    "conical3": {
        "initial": dict([("alpha%d" % i, DEG10) for i in range(3)]
                        + [("beta%d" % i, DEG10) for i in range(3)]
                        + [("omega%d" % i, 0.0) for i in range(3)]
                        + [("delta%d" % i, 0.0) for i in range(3)]),
        "constants": dict(
            [("l%d" % i, 10.0) for i in range(3)]
            + [("m%d" % i, 5.0) for i in range(3)]
            + [("M%d" % i, 10.0) for i in range(3)]
            + [("Ixx%d" % i, 1.0 / 12.0 * 10.0 * (3.0 * 0.5**2 + 10.0**2))
               for i in range(3)]
            + [("Iyy%d" % i, 10.0 * 0.5**2) for i in range(3)]
            + [("Izz%d" % i, 1.0 / 12.0 * 10.0 * (3.0 * 0.5**2 + 10.0**2))
               for i in range(3)]
            + [("g", 9.8)]),
        "specifieds": {},
    },
}


# ---------------------------------------------------------------------------
# Child processes
# ---------------------------------------------------------------------------

class _StopAfterKanes(Exception):
    pass


def _import_models(stop_after_kanes):
    """Import make_reference with KanesMethod.kanes_equations wrapped so that
    its entry and exit times are recorded (and, optionally, the model
    function is stopped right after it)."""
    sys.dont_write_bytecode = True  # no __pycache__ in tests/reference
    sys.path.insert(0, REFDIR)
    import make_reference  # noqa: E402
    import sympy.physics.mechanics as me

    stamps = {}
    orig = me.KanesMethod.kanes_equations

    def wrapped(self, *args, **kwargs):
        stamps["kanes_start"] = time.perf_counter()
        out = orig(self, *args, **kwargs)
        stamps["kanes_end"] = time.perf_counter()
        stamps["kane"] = self
        if stop_after_kanes:
            raise _StopAfterKanes()
        return out

    me.KanesMethod.kanes_equations = wrapped
    return make_reference, stamps


def child_derive(model):
    make_reference, stamps = _import_models(stop_after_kanes=True)
    build = getattr(make_reference, model)
    t0 = time.perf_counter()
    try:
        build()
    except _StopAfterKanes:
        pass
    else:
        raise RuntimeError("kanes_equations was not called")
    return {"model": model, "derivation_s": stamps["kanes_end"] - t0,
            "kanes_eq_s": stamps["kanes_end"] - stamps["kanes_start"]}


def _ops(kane):
    import sympy as sm
    mm = kane.mass_matrix_full
    ff = kane.forcing_full
    exprs = list(mm) + list(ff)
    t0 = time.perf_counter()
    ops_mm = sum(sm.count_ops(e, visual=False) for e in mm)
    ops_f = sum(sm.count_ops(e, visual=False) for e in ff)
    t1 = time.perf_counter()
    repl, red = sm.cse(exprs)
    t2 = time.perf_counter()
    ops_cse = (sum(sm.count_ops(r, visual=False) for _, r in repl)
               + sum(sm.count_ops(e, visual=False) for e in red))
    return {"ops_raw": int(ops_mm + ops_f), "ops_mm_full": int(ops_mm),
            "ops_forcing_full": int(ops_f), "ops_after_cse": int(ops_cse),
            "cse_replacements": len(repl), "count_ops_s": t1 - t0,
            "cse_s": t2 - t1}


def _name(sym):
    """'alpha0' for the dynamicsymbol alpha0(t), str() otherwise."""
    return sym.func.__name__ if getattr(sym, "args", ()) else str(sym)


def _check_values(model, spec, constants, specifieds, states):
    exp = EXPECTED[model]
    doc = spec["doc"]
    for key, syms in (("initial", states), ("constants", constants),
                      ("specifieds", specifieds)):
        got = {_name(s): float(doc[key][s]) for s in syms}
        want = exp[key]
        assert set(got) == set(want), (key, sorted(got), sorted(want))
        for name in want:
            assert abs(got[name] - want[name]) <= 1e-15 * max(1.0, abs(want[name])), \
                (key, name, got[name], want[name])


def child_bench(model):
    import timeit
    import numpy as np
    import sympy as sm
    from pydy.codegen.ode_function_generators import generate_ode_function
    from pydy.system import System

    make_reference, stamps = _import_models(stop_after_kanes=False)
    build = getattr(make_reference, model)
    t0 = time.perf_counter()
    spec = build()
    derivation_in_process = stamps["kanes_end"] - t0
    kane = spec["kane"]
    assert stamps["kane"] is kane

    q = list(kane.q)
    u = list(kane.u)
    states = q + u
    syst = System(kane)
    constants = sorted(syst.constants_symbols, key=str)
    specifieds = sorted(syst.specifieds_symbols, key=str)
    _check_values(model, spec, constants, specifieds, states)

    doc = spec["doc"]
    x = np.array([doc["initial"][s] for s in states], dtype=float)
    p = np.array([doc["constants"][c] for c in constants], dtype=float)
    r = np.array([doc["specifieds"][s] for s in specifieds], dtype=float)

    kdd = kane.kindiffdict()
    kin_rhs = sm.Matrix([kdd[qi.diff()] for qi in q])
    kwargs = {"mass_matrix": kane.mass_matrix,
              "coordinate_derivatives": kin_rhs,
              "constants_arg_type": "array"}
    if specifieds:
        kwargs["specifieds"] = specifieds
        kwargs["specifieds_arg_type"] = "array"
        stmt = "rhs(x, 0.0, r, p)"
    else:
        stmt = "rhs(x, 0.0, p)"

    out = {"model": model, "states": [str(s) for s in states],
           "constants": [str(c) for c in constants],
           "specifieds": [str(s) for s in specifieds],
           "x0": x.tolist(), "p": p.tolist(), "r": r.tolist(),
           "call": stmt, "derivation_in_process_s": derivation_in_process,
           "kanes_eq_in_process_s": stamps["kanes_end"] - stamps["kanes_start"]}
    values = {}
    for gen in ("lambdify", "cython"):
        tg = time.perf_counter()
        rhs = generate_ode_function(kane.forcing, q, u, constants,
                                    generator=gen, **kwargs)
        out["gen_s_" + gen] = time.perf_counter() - tg
        env = {"rhs": rhs, "x": x, "r": r, "p": p}
        values[gen] = np.array(eval(stmt, env), dtype=float)  # copy
        timer = timeit.Timer(stmt, globals=env)
        # Batch size: first of 1, 2, 5, 10, ... taking >= 0.2 s (autorange,
        # which also warms up); if any of the 7 timed batches then comes out
        # shorter than 0.2 s (the machine's speed varies), scale the batch
        # size up and time all 7 again, so every batch is >= 0.2 s.
        number, _ = timer.autorange()
        while True:
            batches = timer.repeat(repeat=N_REPEAT, number=number)
            if min(batches) >= MIN_BATCH_S:
                break
            number = int(number * 1.25 * MIN_BATCH_S / min(batches)) + 1
        per_call = [b / number * 1e6 for b in batches]
        out["rhs_us_" + gen] = statistics.median(per_call)
        out["rhs_us_all_" + gen] = per_call
        out["timeit_number_" + gen] = number
    diff = np.max(np.abs(values["lambdify"] - values["cython"])
                  / np.maximum(1.0, np.abs(values["lambdify"])))
    assert diff < 1e-12, diff
    out["rhs_x0"] = values["lambdify"].tolist()
    out["max_rel_diff_lambdify_vs_cython"] = float(diff)
    out.update(_ops(kane))
    return out


# ---------------------------------------------------------------------------
# Driver
# ---------------------------------------------------------------------------

class ForeignLoad:
    """Samples /proc every 0.2 s and adds up the CPU time used by processes
    outside this driver's own process tree (e.g. a compiler started by
    someone else on this shared machine); kernel threads are left out."""

    def __init__(self, interval=0.2):
        import threading
        self.interval = interval
        self.tick = os.sysconf("SC_CLK_TCK")
        self.me = os.getpid()
        self.lock = threading.Lock()
        self.cpu_s = 0.0
        self.names = {}
        self.last = self._sample()
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _sample(self):
        procs = {}
        for d in os.listdir("/proc"):
            if not d.isdigit():
                continue
            try:
                with open("/proc/%s/stat" % d) as fh:
                    st = fh.read()
            except OSError:
                continue
            rp = st.rindex(")")
            comm = st[st.index("(") + 1:rp]
            f = st[rp + 2:].split()
            # f[1] = ppid, f[11] = utime, f[12] = stime (clock ticks),
            # f[19] = start time (tells a reused pid from the old process;
            # comm is not used for that since kernel workers rename)
            procs[int(d)] = (comm, int(f[1]), int(f[11]) + int(f[12]),
                             int(f[19]))
        return procs

    def _own(self, procs):
        own = {self.me}
        changed = True
        while changed:
            changed = False
            for pid, (_, ppid, _, _) in procs.items():
                if ppid in own and pid not in own:
                    own.add(pid)
                    changed = True
        return own

    def _run(self):
        while not self.stop.wait(self.interval):
            now = self._sample()
            own = self._own(now)
            with self.lock:
                for pid, (comm, ppid, ticks, start) in now.items():
                    if pid in own or pid == 2 or ppid == 2:
                        continue  # ours, or a kernel thread
                    old = self.last.get(pid)
                    base = old[2] if old is not None and old[3] == start else 0
                    d = (ticks - base) / self.tick
                    if d > 0:
                        self.cpu_s += d
                        self.names[comm] = self.names.get(comm, 0.0) + d
                self.last = now

    def read_and_reset(self):
        with self.lock:
            out = (self.cpu_s, dict(self.names))
            self.cpu_s = 0.0
            self.names = {}
        return out

    def close(self):
        self.stop.set()
        self.thread.join()


LOAD = None  # ForeignLoad, set by driver()
MAX_TRIES = 30


def _wait_quiet(window_s=5.0, max_cpu_s=0.1, timeout_s=1800.0):
    """Wait until a window_s window passes with (almost) no foreign CPU."""
    t_end = time.time() + timeout_s
    LOAD.read_and_reset()
    while time.time() < t_end:
        time.sleep(window_s)
        cpu, names = LOAD.read_and_reset()
        if cpu <= max_cpu_s:
            return
    raise RuntimeError("machine never became quiet")


def run_child(mode, model):
    """Run one measurement process.  Before it, wait for the machine to be
    quiet; if other processes used more than max(0.2 s, 2 % of the wall
    time) of CPU while it ran, discard the result and run it again."""
    cmd = [sys.executable, os.path.abspath(__file__), mode, model]
    for attempt in range(1, MAX_TRIES + 1):
        _wait_quiet()
        LOAD.read_and_reset()
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        time.sleep(2 * LOAD.interval)  # let the sampler see the end
        cpu, names = LOAD.read_and_reset()
        if proc.returncode != 0:
            sys.stderr.write(proc.stdout + proc.stderr)
            raise RuntimeError("failed: " + " ".join(cmd))
        if cpu <= max(0.2, 0.02 * wall):
            break
        top = sorted(names.items(), key=lambda kv: -kv[1])[:4]
        print("  (discarded %s %s: other processes used %.2f CPU s during "
              "%.1f s: %s)" % (mode, model, cpu, wall,
                               ", ".join("%s %.2f" % kv for kv in top)),
              flush=True)
    else:
        raise RuntimeError("too many disturbed runs: " + " ".join(cmd))
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith(MARK)]
    assert len(lines) == 1, proc.stdout
    out = json.loads(lines[0][len(MARK):])
    out["attempts"] = attempt
    out["foreign_cpu_s"] = cpu
    return out


def versions():
    from importlib.metadata import version
    pk = ("pydy", "sympy", "numpy", "scipy", "Cython", "setuptools", "mpmath")
    v = {k: version(k) for k in pk}
    v["python"] = sys.version.split()[0]
    try:
        v["gcc"] = subprocess.run(["gcc", "--version"], capture_output=True,
                                  text=True).stdout.splitlines()[0]
    except (OSError, IndexError):
        v["gcc"] = "?"
    return v


def driver(json_out):
    med = statistics.median
    global LOAD
    LOAD = ForeignLoad()
    results = {"versions": versions(), "models": {}}
    t_all = time.perf_counter()
    for model in MODELS:
        derives = []
        for i in range(N_PROC):
            d = run_child("derive", model)
            print("%s derive %d: %.4f s (kanes_eq %.4f s)"
                  % (model, i + 1, d["derivation_s"], d["kanes_eq_s"]),
                  flush=True)
            derives.append(d)
        benches = []
        for i in range(N_PROC):
            b = run_child("bench", model)
            print("%s bench %d: rhs lambdify %.2f us, cython %.2f us, "
                  "gen %.3f / %.2f s, ops %d -> %d"
                  % (model, i + 1, b["rhs_us_lambdify"], b["rhs_us_cython"],
                     b["gen_s_lambdify"], b["gen_s_cython"], b["ops_raw"],
                     b["ops_after_cse"]), flush=True)
            benches.append(b)
        for key in ("ops_raw", "ops_after_cse", "ops_mm_full",
                    "ops_forcing_full", "cse_replacements"):
            assert len({b[key] for b in benches}) == 1, (model, key)
        summary = {
            "derivation_s": med(d["derivation_s"] for d in derives),
            "kanes_eq_s": med(d["kanes_eq_s"] for d in derives),
            "derivation_runs_s": [d["derivation_s"] for d in derives],
            "rhs_us_lambdify": med(b["rhs_us_lambdify"] for b in benches),
            "rhs_us_cython": med(b["rhs_us_cython"] for b in benches),
            "rhs_us_lambdify_runs": [b["rhs_us_lambdify"] for b in benches],
            "rhs_us_cython_runs": [b["rhs_us_cython"] for b in benches],
            "gen_s_lambdify": med(b["gen_s_lambdify"] for b in benches),
            "gen_s_cython": med(b["gen_s_cython"] for b in benches),
        }
        for key in ("ops_raw", "ops_after_cse", "ops_mm_full",
                    "ops_forcing_full", "cse_replacements"):
            summary[key] = benches[0][key]
        summary["n_states"] = len(benches[0]["states"])
        results["models"][model] = {"summary": summary, "derive": derives,
                                    "bench": benches}
    results["wall_s"] = time.perf_counter() - t_all

    print()
    print("| model | states | derivation s | kanes_eq s | lambdify gen s | "
          "cython gen s | rhs µs lambdify | rhs µs cython | ops raw | "
          "ops after cse |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for model in MODELS:
        s = results["models"][model]["summary"]
        print("| %s | %d | %.3f | %.3f | %.3f | %.2f | %.2f | %.2f | %d | %d |"
              % (model, s["n_states"], s["derivation_s"], s["kanes_eq_s"],
                 s["gen_s_lambdify"], s["gen_s_cython"], s["rhs_us_lambdify"],
                 s["rhs_us_cython"], s["ops_raw"], s["ops_after_cse"]))
    print()
    print("per-process runs:")
    for model in MODELS:
        s = results["models"][model]["summary"]
        print("  %s: derivation %s s; rhs lambdify %s us; rhs cython %s us"
              % (model, ", ".join("%.4f" % v for v in s["derivation_runs_s"]),
                 ", ".join("%.2f" % v for v in s["rhs_us_lambdify_runs"]),
                 ", ".join("%.2f" % v for v in s["rhs_us_cython_runs"])))
    print("versions:", json.dumps(results["versions"]))
    print("wall time: %.1f s" % results["wall_s"])
    if json_out:
        with open(json_out, "w") as fh:
            json.dump(results, fh, indent=1)
            fh.write("\n")
        print("wrote", json_out)


def main(argv):
    if len(argv) == 2 and argv[0] in ("derive", "bench") and argv[1] in MODELS:
        fn = child_derive if argv[0] == "derive" else child_bench
        print(MARK + json.dumps(fn(argv[1])), flush=True)
    elif not argv or (len(argv) == 2 and argv[0] == "--json"):
        driver(argv[1] if argv else None)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
