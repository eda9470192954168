#!/usr/bin/env python3
"""The edit-compile loop (BENCHMARKS.md, "Edit-compile loop").

1. Each example rebuilt after a `touch` (`cargo build --release --example
   X`, what a user runs after editing the model): wall time, median of
   ROUNDS, and the macro's time per model from `RUDY_TIMING=1` (proc macros
   are built unoptimized in the release profile too, as in a user's build).
2. The bicycle alone in a crate (the example's model text, its default
   form only, with a `main` that calls `rhs`, `linearize` and a
   simulation), rebuilt after a `touch` in release and in debug: the macro
   plus rustc on the generated code, without the example's plotting.

Standard library only. `python3 benches/compare/edit_loop.py [ROUNDS]`; one
JSON line per measurement on stdout.
"""

import json
import os
import re
import statistics
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORK = os.path.join(ROOT, "target", "editloop")
EXAMPLES = ["mass_spring_damper", "chaos_pendulum", "multi_dof_holonomic", "astrobee",
            "three_link_conical_pendulum", "carvallo_whipple", "n_body_pendulum"]

MAIN = """
fn main() {
    let p = CarvalloWhippleConstants::from_array(&[0.3; CarvalloWhipple::N_CONSTANTS]);
    let r = CarvalloWhippleSpecifieds::from_array(&[0.0; CarvalloWhipple::N_SPECIFIEDS]);
    let x = [0.1; CarvalloWhipple::N_STATES];
    println!("{:?}", CarvalloWhipple::rhs(0.0, &x, &r, &p));
    println!("{:?}", CarvalloWhipple::linearize(&x, &r, &p).map(|(a, _)| a[(0, 0)]));
    let run = Simulation::new(CarvalloWhipple, p, CarvalloWhippleState::from_array(&x))
        .times(linspace(0.0, 0.1, 3))
        .run();
    println!("{:?}", run.map(|t| t.steps()));
}
"""


def run(cmd, cwd, env_extra=None):
    env = dict(os.environ, **(env_extra or {}))
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-2000:])
    return wall, r.stderr


def macro_ms(stderr):
    """The macro's phases summed per model (RUDY_TIMING lines)."""
    out = {}
    for name, ms in re.findall(r"rudy: (\w+) [^:]*: ([0-9.]+) ms", stderr):
        out[name] = out.get(name, 0.0) + float(ms)
    return out


def touch_and_build(path, cmd, cwd, rounds, env_extra=None):
    walls, macros = [], []
    for _ in range(rounds):
        os.utime(path)
        wall, err = run(cmd, cwd, dict(env_extra or {}, RUDY_TIMING="1"))
        walls.append(wall)
        macros.append(macro_ms(err))
    per_model = {k: statistics.median(m[k] for m in macros) for k in macros[0]}
    return statistics.median(walls), min(walls), max(walls), per_model


def bicycle_crate():
    d = os.path.join(WORK, "bicycle")
    os.makedirs(os.path.join(d, "src"), exist_ok=True)
    text = open(os.path.join(ROOT, "examples", "carvallo_whipple.rs")).read()
    model = text[: text.index("carvallo_whipple!(CarvalloWhipple);") + len("carvallo_whipple!(CarvalloWhipple);")]
    with open(os.path.join(d, "Cargo.toml"), "w") as f:
        f.write('[package]\nname = "editloop_bicycle"\nversion = "0.0.0"\nedition = "2021"\npublish = false\n\n'
                f'[dependencies]\nrudy = {{ path = "{ROOT}" }}\n\n[workspace]\n')
    with open(os.path.join(d, "src", "main.rs"), "w") as f:
        f.write(model + "\n" + MAIN)
    return d


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    print(json.dumps({"date": time.strftime("%Y-%m-%d %H:%M"), "load": os.getloadavg()[0]}), flush=True)
    for example in EXAMPLES:
        cmd = ["cargo", "build", "--quiet", "--release", "--example", example]
        run(cmd, ROOT)
        path = os.path.join(ROOT, "examples", example + ".rs")
        median, lo, hi, macros = touch_and_build(path, cmd, ROOT, rounds)
        print(json.dumps({"example": example, "rebuild_s": median, "min_s": lo, "max_s": hi, "macro_ms": macros}),
              flush=True)
    d = bicycle_crate()
    env = {"CARGO_TARGET_DIR": os.path.join(WORK, "target")}
    for profile in ("release", "debug"):
        cmd = ["cargo", "build", "--quiet"] + (["--release"] if profile == "release" else [])
        run(cmd, d, env)
        median, lo, hi, macros = touch_and_build(os.path.join(d, "src", "main.rs"), cmd, d, rounds, env)
        print(json.dumps({"bicycle_alone": profile, "rebuild_s": median, "min_s": lo, "max_s": hi,
                          "macro_ms": macros}), flush=True)


if __name__ == "__main__":
    main()
