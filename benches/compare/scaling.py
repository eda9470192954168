#!/usr/bin/env python3
"""How rudy's costs grow with model size (BENCHMARKS.md, "Scale").

For each library family and size this writes a small crate that expands
the family with `rudy::FAMILY!(pub struct ScaleModel, n)` into
`target/scaling/crates/`, builds it in debug and release (dependencies built
once, in a shared target directory, before anything is timed) and runs it.
Per model it records:

- the macro's own time (`RUDY_TIMING`; the release build runs the macro
  compiled with optimizations, the debug build the unoptimized macro);
- the wall time of rebuilding the model's crate alone (`touch` + `cargo
  build`), in debug and release: the macro plus rustc on the generated code;
- the release binary's machine code for the model (`nm --size-sort`: every
  symbol that names `ScaleModel`, plus the `#[inline(never)]` entry the
  timing loop calls, into which rustc inlines `rhs`);
- `OPS_EVAL`, `OPS_RHS`, `OPS_JACOBIAN`;
- rhs ns per call (median of 15 batches of at least 20 ms) and a whole
  simulation (Dormand-Prince at odeint's default tolerances, 10 s, 101
  samples; median of up to 15 runs).

Standard library only. `python3 benches/compare/scaling.py [family:n ...]`;
one JSON line per model on stdout. Families: pend (n_link_pendulum_on_cart),
mmsd (multi_mass_spring_damper), chain (n_body_pendulum_relative, recursive),
chainkane (the same by Kane's method) and chaincollide (the recursive chain with
the seed's collision springs, r = 0.6, k = 100).
"""

import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WORK = os.path.join(ROOT, "target", "scaling")
TARGET = os.path.join(WORK, "target")
DEFAULT = ([f"pend:{n}" for n in (1, 2, 5, 10, 20, 40)]
           + [f"mmsd:{n}" for n in (1, 2, 5, 10, 20, 40)]
           + [f"chain:{n}" for n in (1, 2, 5, 10, 20)]
           + [f"chainkane:{n}" for n in (1, 2, 5, 10)])

MACRO = {"pend": "n_link_pendulum_on_cart", "mmsd": "multi_mass_spring_damper", "chain": "n_body_pendulum_relative",
         "chainkane": "n_body_pendulum_relative", "chaincollide": "n_body_pendulum_relative"}


def setup(family, n):
    """Rust expressions for the parameters, a state and the inputs."""
    if family == "pend":
        q = ["0.0"] + ["-std::f64::consts::FRAC_PI_2 + 0.1"] * n
        return (f"ScaleModelConstants {{ g: 9.81, m: [1.0; {n + 1}], l: [1.0; {n}] }}",
                f"ScaleModelState {{ q: [{', '.join(q)}], u: [0.0; {n + 1}] }}",
                "ScaleModelSpecifieds { F: 0.0 }")
    if family == "mmsd":
        return (f"ScaleModelConstants {{ m: [1.0; {n}], k: [10.0; {n}], c: [0.5; {n}] }}",
                f"ScaleModelState {{ x: [0.1; {n}], v: [0.0; {n}] }}",
                "ScaleModelSpecifieds {}")
    # The chain (either derivation) hanging down (the first body turned by pi about x), each
    # joint bent a little.
    q = []
    for i in range(n):
        q += ["std::f64::consts::PI + 0.2" if i == 0 else "0.2", "0.1", "-0.1"]
    collide = ", r: 0.6, k: 100.0" if family == "chaincollide" else ""
    return (f"ScaleModelConstants {{ g: 9.81, m: 1.0, l: 1.0, iXX: 0.05, iYY: 0.02, iZZ: 0.05{collide} }}",
            f"ScaleModelState {{ q: [{', '.join(q)}], u: [0.0; {3 * n}] }}",
            "ScaleModelSpecifieds {}")


MAIN = """use rudy::prelude::*;
use std::hint::black_box;
use std::time::Instant;

rudy::{macro}!({kane}pub struct ScaleModel, {n}{collide});

const NX: usize = ScaleModel::N_STATES;

#[inline(never)]
fn scale_rhs(x: &[f64; NX], r: &ScaleModelSpecifieds, p: &ScaleModelConstants) -> [f64; NX] {{
    ScaleModel::rhs(0.0, x, r, p).unwrap()
}}

fn median(mut v: Vec<f64>) -> f64 {{
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}}

fn main() {{
    let p = {params};
    let x0 = {state};
    let r = {inputs};
    let x: [f64; NX] = x0.into();
    let mut batch = 1u64;
    loop {{
        let t = Instant::now();
        for _ in 0..batch {{
            black_box(scale_rhs(black_box(&x), &r, black_box(&p)));
        }}
        if t.elapsed().as_secs_f64() > 0.02 {{
            break;
        }}
        batch *= 2;
    }}
    let samples: Vec<f64> = (0..15)
        .map(|_| {{
            let t = Instant::now();
            for _ in 0..batch {{
                black_box(scale_rhs(black_box(&x), &r, black_box(&p)));
            }}
            t.elapsed().as_secs_f64() * 1e9 / batch as f64
        }})
        .collect();
    let rhs_ns = median(samples);
    let mut sims = Vec::new();
    let mut stats = (0, 0);
    let start = Instant::now();
    while sims.len() < 15 && (sims.len() < 3 || start.elapsed().as_secs_f64() < 2.0) {{
        let t = Instant::now();
        let traj = Simulation::new(ScaleModel, p, x0).times(linspace(0.0, 10.0, 101)).run().unwrap();
        sims.push(t.elapsed().as_secs_f64() * 1e3);
        stats = (traj.steps(), traj.rhs_evaluations());
    }}
    println!(
        "{{{{\\"rhs_ns\\": {{rhs_ns}}, \\"sim_ms\\": {{}}, \\"steps\\": {{}}, \\"rhs_evaluations\\": {{}}, \\"ops_eval\\": {{}}, \\"ops_rhs\\": {{}}, \\"ops_jacobian\\": {{}}}}}}",
        median(sims),
        stats.0,
        stats.1,
        ScaleModel::OPS_EVAL,
        ScaleModel::OPS_RHS,
        ScaleModel::OPS_JACOBIAN
    );
}}
"""


def write_crate(family, n):
    name = f"scale_{family}_{n}"
    d = os.path.join(WORK, "crates", name)
    os.makedirs(os.path.join(d, "src"), exist_ok=True)
    params, state, inputs = setup(family, n)
    with open(os.path.join(d, "Cargo.toml"), "w") as f:
        f.write(f'[package]\nname = "{name}"\nversion = "0.0.0"\nedition = "2021"\npublish = false\n\n'
                f'[dependencies]\nrudy = {{ path = "{ROOT}" }}\n\n[workspace]\n')
    with open(os.path.join(d, "src", "main.rs"), "w") as f:
        f.write(MAIN.format(macro=MACRO[family], kane="kane: " if family == "chainkane" else "", n=n,
                            collide=", collisions" if family == "chaincollide" else "",
                            params=params, state=state, inputs=inputs))
    return name, d


def cargo(d, release, env_extra=None):
    env = dict(os.environ, CARGO_TARGET_DIR=TARGET, **(env_extra or {}))
    cmd = ["cargo", "build", "--quiet"] + (["--release"] if release else [])
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-2000:])
    return wall, r.stderr


def macro_ms(stderr):
    """The sum of the macro's phases for ScaleModel (RUDY_TIMING lines)."""
    return sum(float(m) for m in re.findall(r"rudy: ScaleModel [^:]*: ([0-9.]+) ms", stderr))


def code_bytes(binary):
    out = subprocess.run(["nm", "-C", "-S", "--size-sort", binary], capture_output=True, text=True).stdout
    total = 0
    for line in out.splitlines():
        parts = line.split(maxsplit=3)
        if len(parts) == 4 and parts[2] in "tTwW" and ("ScaleModel" in parts[3] or "scale_rhs" in parts[3]):
            total += int(parts[1], 16)
    return total


def measure(spec):
    family, n = spec.split(":")
    n = int(n)
    name, d = write_crate(family, n)
    out = {"model": spec}
    # Dependencies first (untimed), then the model's crate alone.
    for release in (False, True):
        cargo(d, release)
        os.utime(os.path.join(d, "src", "main.rs"))
        wall, err = cargo(d, release, {"RUDY_TIMING": "1"})
        key = "release" if release else "debug"
        out[f"build_{key}_s"] = wall
        out[f"macro_{key}_ms"] = macro_ms(err)
    binary = os.path.join(TARGET, "release", name)
    out["code_bytes"] = code_bytes(binary)
    run = subprocess.run([binary], capture_output=True, text=True, timeout=600)
    out.update(json.loads(run.stdout.strip().splitlines()[-1]))
    return out


def main():
    rustc = subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip()
    print(json.dumps({"rustc": rustc, "date": time.strftime("%Y-%m-%d")}), flush=True)
    for spec in sys.argv[1:] or DEFAULT:
        try:
            print(json.dumps(measure(spec)), flush=True)
        except Exception as e:
            print(json.dumps({"model": spec, "error": str(e)[-500:]}), flush=True)


if __name__ == "__main__":
    main()
