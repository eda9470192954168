#!/usr/bin/env python3
"""Tables (markdown, on stdout) and log-scale plots (docs/scale_*.svg, .png)
of the scale benchmarks, from the measurements in benches/results/:

- `scaling.jsonl`: `benches/compare/scaling.py` (rudy: builds, code size,
  operations, rhs, simulation);
- `derive_scale.txt`: `cargo bench -p dyn-macros --bench derive -- scale`
  (the macro's expansion time, optimized macro);
- `pydy_scaling.jsonl`: `benches/compare/pydy_scaling.py` (PyDy for the sizes
  RESULTS.md lacks);
- `peers_native.jsonl`: `benches/compare/peers_native.py` (Pinocchio and
  MuJoCo in their own C and C++ loops, the planar chain);
- and PyDy's main table in tests/reference/pydy/RESULTS.md.

    $PY benches/compare/report.py [RESULTS_DIR]   # PY: a Python with matplotlib

RESULTS_DIR (default benches/results) holds the rudy-side files of one
measurement window (`window.sh` writes them); PyDy's are read from
benches/results.
"""

import json
import math
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PYDY_RESULTS = os.path.join(ROOT, "benches", "results")
RESULTS = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else PYDY_RESULTS
DOCS = os.path.join(ROOT, "docs")
FAMILIES = {"pend": "n_link_pendulum_on_cart", "mmsd": "multi_mass_spring_damper",
            "chain": "n_body_pendulum_relative (recursive)", "chainkane": "n_body_pendulum_relative (Kane's method)"}
# The derive bench's names.
BENCH_NAMES = {"pend": "n_link_pendulum_on_cart", "mmsd": "multi_mass_spring_damper", "chain": "n_body_pendulum_relative",
               "chainkane": "n_body_pendulum_relative_kane"}


def jsonl(name, where=None):
    path = os.path.join(where or RESULTS, name)
    if not os.path.exists(path):
        return {}
    out = {}
    for line in open(path):
        d = json.loads(line)
        if "model" in d:
            out[d["model"]] = d
    return out


def seconds(value, unit):
    return float(value) * {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}[unit]


def derive_times():
    """Median expansion time per model from divan's table."""
    path = os.path.join(RESULTS, "derive_scale.txt")
    out = {}
    if not os.path.exists(path):
        return out
    for line in open(path):
        m = re.search(r"─ (\S+)\s+[0-9.]+ \S+\s+│ [0-9.]+ \S+\s+│ ([0-9.]+) (\S+)", line)
        if m:
            family, _, n = m.group(1).partition(":")
            for short, long in BENCH_NAMES.items():
                if family == long:
                    out[f"{short}:{n}"] = seconds(m.group(2), m.group(3))
    return out


def pydy_results():
    """PyDy's main table (RESULTS.md): derivation s, cython rhs us, ops after cse."""
    out = {}
    text = open(os.path.join(ROOT, "tests", "reference", "pydy", "RESULTS.md")).read()
    for line in text.split("## Secondary figures")[0].splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 13 or not re.match(r"^(pend|mmsd)\d+", cells[0]):
            continue
        name = re.match(r"^(pend|mmsd)(\d+)", cells[0])
        key = f"{name.group(1)}:{name.group(2)}"
        out[key] = {"derivation_s": float(cells[2]), "cython_rhs_us": float(cells[7]),
                    "ops_after_cse": int(cells[12]), "source": "RESULTS.md"}
    return out


def fmt_time(s):
    if s is None:
        return ""
    if s < 1e-6:
        return f"{s * 1e9:.0f} ns" if s >= 1e-8 else f"{s * 1e9:.1f} ns"
    if s < 1e-3:
        return f"{s * 1e6:.2f} µs" if s < 1e-5 else f"{s * 1e6:.1f} µs"
    if s < 1:
        return f"{s * 1e3:.1f} ms" if s < 0.1 else f"{s * 1e3:.0f} ms"
    return f"{s:.1f} s"


def main():
    rudy = jsonl("scaling.jsonl")
    derive = derive_times()
    pydy = jsonl("pydy_scaling.jsonl", PYDY_RESULTS)
    # RESULTS.md's figures (a quiet machine, the reference method) where it
    # has the model; ours for the rest.
    for k, v in pydy_results().items():
        pydy[k] = v
    peers = jsonl("peers_native.jsonl")
    os.makedirs(DOCS, exist_ok=True)
    series = {}
    for fam in FAMILIES:
        ns = sorted({int(k.split(":")[1]) for k in list(rudy) + list(derive) if k.startswith(fam + ":")})
        if not ns:
            continue
        print(f"\n### {FAMILIES[fam]}\n")
        head = ["n", "states", "derivation (release macro)", "PyDy derivation", "ops rhs", "ops M+f",
                "SymPy ops after cse", "build debug", "build release", "code", "rhs", "PyDy Cython rhs",
                "Cython / rudy"]
        if fam == "pend":
            head += ["Pinocchio aba (C++ loop)", "MuJoCo mj_forward (C loop)"]
        head += ["10 s simulation"]
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for n in ns:
            key = f"{fam}:{n}"
            # SymPy derives the same chain either way; the peers see one chain.
            other = key.replace("chainkane", "chain")
            r, p, pe = rudy.get(key, {}), pydy.get(other, {}), peers.get(other, {})
            states = r.get("states") or {"pend": 2 * (n + 1), "mmsd": 2 * n, "chain": 6 * n, "chainkane": 6 * n}[fam]
            rhs = r.get("rhs_ns")
            cy = p.get("cython_rhs_us")
            row = [str(n), str(states), fmt_time(derive.get(key)),
                   fmt_time(p.get("derivation_s")) if "derivation_s" in p else ("> 10 min" if p.get("timeout") else ""),
                   f"{r['ops_rhs']:,}" if "ops_rhs" in r else "", f"{r['ops_eval']:,}" if "ops_eval" in r else "",
                   f"{p['ops_after_cse']:,}" if "ops_after_cse" in p else "",
                   fmt_time(r.get("build_debug_s")), fmt_time(r.get("build_release_s")),
                   f"{r['code_bytes'] / 1024:.1f} KiB" if "code_bytes" in r else "",
                   fmt_time(rhs * 1e-9) if rhs else "", f"{cy:.1f} µs" if cy else "",
                   f"{cy * 1e3 / rhs:.0f}x" if cy and rhs else ""]
            if fam == "pend":
                row += [fmt_time(pe["pinocchio_aba_us"] * 1e-6) if "pinocchio_aba_us" in pe else "",
                        fmt_time(pe["mujoco_mj_forward_us"] * 1e-6) if "mujoco_mj_forward_us" in pe else ""]
            row += [fmt_time(r["sim_ms"] * 1e-3) if "sim_ms" in r else ""]
            print("| " + " | ".join(row) + " |")
            s = series.setdefault(fam, {})
            for name, value in [("rudy derivation", derive.get(key)), ("PyDy derivation", p.get("derivation_s")),
                                ("rudy ops (rhs)", r.get("ops_rhs")), ("rudy ops (M, f)", r.get("ops_eval")),
                                ("SymPy ops after cse", p.get("ops_after_cse")),
                                ("rustc debug", r.get("build_debug_s")), ("rustc release", r.get("build_release_s")),
                                ("rudy rhs", rhs * 1e-3 if rhs else None), ("PyDy Cython rhs", cy),
                                ("Pinocchio aba", pe.get("pinocchio_aba_us") or pe.get("pinocchio_aba_quaternion_us")),
                                ("MuJoCo mj_forward", pe.get("mujoco_mj_forward_us"))]:
                if value:
                    s.setdefault(name, []).append((n, value))
        # Growth exponent of the derivation, least squares on log-log.
        pts = [(n, derive[f"{fam}:{n}"]) for n in ns if f"{fam}:{n}" in derive and n >= 5]
        if len(pts) >= 2:
            xs = [math.log(n) for n, _ in pts]
            ys = [math.log(t) for _, t in pts]
            mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
            slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
            print(f"\nDerivation time grows as n^{slope:.2f} (least squares over n >= 5).")
    plots(series)


def plots(series):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figures = {
        "derivation": (["rudy derivation", "PyDy derivation"], "derivation time [s]"),
        "operations": (["rudy ops (rhs)", "rudy ops (M, f)", "SymPy ops after cse"], "operations"),
        "build": (["rustc debug", "rustc release"], "rebuild of the model's crate [s]"),
        "rhs": (["rudy rhs", "PyDy Cython rhs", "Pinocchio aba", "MuJoCo mj_forward"], "forward dynamics per call [µs]"),
    }
    for fig_name, (names, label) in figures.items():
        fig, axes = plt.subplots(1, len(series), figsize=(5 * len(series), 4), squeeze=False)
        for ax, (fam, s) in zip(axes[0], series.items()):
            for name in names:
                if name in s:
                    xs, ys = zip(*s[name])
                    ax.loglog(xs, ys, marker="o", label=name)
            ax.set_title(FAMILIES[fam])
            ax.set_xlabel("n")
            ax.set_ylabel(label)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
        fig.tight_layout()
        for ext in ("svg", "png"):
            fig.savefig(os.path.join(DOCS, f"scale_{fig_name}.{ext}"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
