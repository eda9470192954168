#!/usr/bin/env python3
"""Per-call times of a robot's dynamics from its URDF file: Pinocchio's
`aba`, `rnea`, `crba` and `computeABADerivatives` in its own C++ loop
(`native/bench_pin_robot.cpp`) against rudy's kinematic tree
(`rudy::urdf::read_tree_file`: `forward_dynamics`, `inverse_dynamics`,
`mass_matrix`, `aba_derivatives`) in a Rust loop (`benches/bin/robots.rs`),
at the same seeded state, the two accelerations checked equal before the
timings are kept (BENCHMARKS.md). The robots: the UR5 and the Panda (fixed
bases), solo12 and Talos (floating bases) of tests/reference/urdf/.

    python3 -m venv target/venv-peers && target/venv-peers/bin/pip install pin numpy
    apt-get install libeigen3-dev liburdfdom-headers-dev pkg-config
    PY=target/venv-peers/bin/python bash benches/compare/native/build.sh
    cargo build --release -p rudy-benches --features urdf --bin robots
    target/venv-peers/bin/python benches/compare/robots_native.py [ROUNDS]

Each tool times ROUNDS blocks (default 7) of CALLS calls (the derivatives a
quarter of them); the figure is the median block. The two tools alternate
round by round, so a slow phase of the machine hits both. Pinocchio's
`aba` leaves joint damping out; rudy's applies it, so the state's torques
for Pinocchio are rudy's less `damping v`.
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np
import pinocchio as pin

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
URDF = os.path.join(ROOT, "tests", "reference", "urdf")
PIN = os.path.join(ROOT, "target", "peers", "bench_pin_robot")
RUDY = os.path.join(ROOT, "target", "release", "robots")
ROBOTS = (("ur5", "fixed"), ("panda", "fixed"), ("solo12", "free"), ("talos", "free"))
CALLS = int(os.environ.get("ROBOT_CALLS", "20000"))


def state(model, rng):
    q = []
    for j in model.joints[1:]:
        if j.nq == 7:
            quat = rng.normal(size=4)
            q += list(rng.uniform(-1.0, 1.0, 3)) + list(quat / np.linalg.norm(quat))
        else:
            q.append(rng.uniform(-1.0, 1.0))
    return np.array(q), rng.uniform(-1, 1, model.nv), rng.uniform(-1, 1, model.nv), rng.uniform(-1, 1, model.nv)


def run(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split("\n")
    blocks = [list(map(float, line.split())) for line in out if line and line[0].isdigit()]
    aba = next(np.array(list(map(float, line.split()[1:]))) for line in out if line.startswith("aba"))
    return blocks, aba


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    rows = []
    for name, base in ROBOTS:
        path = os.path.join(URDF, name + ".urdf")
        model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if base == "free" else pin.buildModelFromUrdf(path)
        q, v, tau, a = state(model, np.random.default_rng(7))
        with tempfile.TemporaryDirectory() as tmp:
            ours, theirs = os.path.join(tmp, "rudy.txt"), os.path.join(tmp, "pin.txt")
            np.savetxt(ours, np.concatenate([q, v, tau, a]))
            np.savetxt(theirs, np.concatenate([q, v, tau - model.damping * v, a]))
            times = {"rudy": [], "pinocchio": []}
            for _ in range(rounds):
                blocks, ours_aba = run([RUDY, path, base, ours, str(CALLS), "1"])
                times["rudy"] += blocks
                blocks, their_aba = run([PIN, path, base, theirs, str(CALLS), "1"])
                times["pinocchio"] += blocks
        gap = np.max(np.abs(ours_aba - their_aba) / np.maximum(1, np.abs(their_aba)))
        assert gap < 1e-9, f"{name}: the accelerations differ by {gap}"
        med = {tool: [statistics.median(b[k] for b in blocks) for k in range(len(blocks[0]))]
               for tool, blocks in times.items()}
        row = {"robot": name, "base": base, "nv": model.nv, "max_relative_gap": float(gap), **med}
        print(json.dumps(row))
        rows.append(row)
    print("| robot | nv | function | rudy µs | Pinocchio µs | Pinocchio / rudy |", file=sys.stderr)
    print("|---|---|---|---|---|---|", file=sys.stderr)
    for r in rows:
        for k, f in enumerate(["aba", "rnea", "crba", "ABA derivatives"]):
            ours, theirs = r["rudy"][k], r["pinocchio"][k]
            print(f"| {r['robot']} | {r['nv']} | {f} | {ours:.3f} | {theirs:.3f} | {theirs / ours:.2f}x |", file=sys.stderr)
    print("\n| robot | nv | rudy rhs µs | rudy state Jacobian µs | ratio |", file=sys.stderr)
    print("|---|---|---|---|---|", file=sys.stderr)
    for r in rows:
        rhs, jac = r["rudy"][4], r["rudy"][5]
        print(f"| {r['robot']} | {r['nv']} | {rhs:.3f} | {jac:.3f} | {jac / rhs:.1f}x |", file=sys.stderr)


if __name__ == "__main__":
    main()
