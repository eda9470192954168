#!/usr/bin/env python3
"""Forward dynamics per call of the planar chain (PyDy's
`n_link_pendulum_on_cart`), the 3D chain (`n_body_pendulum_relative!`,
ball joints) and that chain with the seed's collision springs between every
pair of balls (`n_body_pendulum_relative!(.., collisions)`; MuJoCo: the
springs in its passive-force callback, Pinocchio: as external forces from
`forwardKinematics`, both computed inside the timed loop) in MuJoCo (`mj_forward`, a C loop), Pinocchio
(`aba`, a C++ loop) and rudy (`rhs`, a Rust loop: `benches/bin/chains.rs`),
at the same states, with the accelerations of the three checked equal
before the timings are kept (BENCHMARKS.md).

    python3 -m venv target/venv-peers && target/venv-peers/bin/pip install mujoco pin numpy
    apt-get install libeigen3-dev pkg-config
    PY=target/venv-peers/bin/python bash benches/compare/native/build.sh
    cargo build --release -p rudy-benches --bin chains
    target/venv-peers/bin/python benches/compare/peers_native.py [ROUNDS]

The chain: a cart on a slide along x (mass 1), then n links on hinges about
z, each a unit mass one unit along its link (MuJoCo and Pinocchio: bodies
with 1e-9 rotational inertia, which MuJoCo needs; rudy: particles), gravity
-9.81 along y. The peers' joint angles are relative to the parent link,
PyDy's (rudy's) absolute from x: phi_i = theta_1 + .. + theta_i, and the
same sums for the rates and accelerations. The state: seeded uniform
relative angles and rates in (-0.3, 0.3).

Each tool times ROUNDS blocks (default 7) of enough calls to last about
50 ms; the figure is the median block. The three tools run one after the
other, round by round, so a slow phase of the machine hits all three. One
JSON line per chain on stdout, then a markdown table on stderr.
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PEERS = os.path.join(ROOT, "target", "peers")
RUDY = os.path.join(ROOT, "target", "release", "chains")
SIZES = tuple(int(s) for s in os.environ.get("PEER_SIZES", "1 2 5 10 20 40").split())
# The colliding chain's ball radius and spring stiffness (rudy's `chains collide3d`).
COLLIDE = ("0.6", "100")
TINY = 1e-9


def mjcf(n):
    body = ('<body name="cart"><joint type="slide" axis="1 0 0"/>'
            f'<inertial pos="0 0 0" mass="1" diaginertia="{TINY} {TINY} {TINY}"/>')
    close = "</body>"
    for i in range(n):
        pos = "0 0 0" if i == 0 else "1 0 0"
        body += (f'<body pos="{pos}"><joint type="hinge" axis="0 0 1"/>'
                 f'<inertial pos="1 0 0" mass="1" diaginertia="{TINY} {TINY} {TINY}"/>')
        close += "</body>"
    return ('<mujoco><option gravity="0 -9.81 0"><flag contact="disable"/></option><worldbody>'
            + body + close + "</worldbody></mujoco>")


def mjcf_chain(n):
    """The 3D chain: n bodies on ball joints, unit mass, inertia (0.05, 0.02,
    0.05) at (0, 0.5, 0), the next joint at (0, 1, 0); gravity -9.81 y (as
    bench_pin_chain.cpp and rudy's n_body_pendulum_relative!)."""
    body, close = "", ""
    for i in range(n):
        pos = "0 0 0" if i == 0 else "0 1 0"
        body += (f'<body pos="{pos}"><joint type="ball"/>'
                 '<inertial pos="0 0.5 0" mass="1" diaginertia="0.05 0.02 0.05"/>')
        close += "</body>"
    return ('<mujoco><option gravity="0 -9.81 0"><flag contact="disable"/></option><worldbody>'
            + body + close + "</worldbody></mujoco>")


def quaternion_xyz(a, b, c):
    """The rotation of body-fixed x-y-z angles (R = Rx(a) Ry(b) Rz(c)) as a
    unit quaternion (w, x, y, z)."""
    def mul(p, q):
        w1, x1, y1, z1 = p
        w2, x2, y2, z2 = q
        return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)
    qx = (np.cos(a / 2), np.sin(a / 2), 0.0, 0.0)
    qy = (np.cos(b / 2), 0.0, np.sin(b / 2), 0.0)
    qz = (np.cos(c / 2), 0.0, 0.0, np.sin(c / 2))
    return mul(mul(qx, qy), qz)


def run(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split("\n")
    times = [float(line) for line in out if line and line[0].isdigit()]
    qacc = next(line for line in out if line.startswith("qacc")).split()[1:]
    return times, np.array([float(v) for v in qacc])


def to_absolute(relative):
    """[x, theta_1..n] -> [x, phi_1..n] (also for rates and accelerations)."""
    out = np.array(relative, dtype=float)
    out[1:] = np.cumsum(relative[1:])
    return out


def agreement(row):
    """The same model in the three tools: rudy's accelerations within 1e-6
    (relative to the largest) of one peer's and within 1e-4 of the other's.
    (At 40 bodies Pinocchio's aba drifts from MuJoCo's and rudy's, which
    agree to 2e-10: 1.4e-5 relative.) Else the row is not timed."""
    d = sorted(row["max_relative_acceleration_difference"].values())
    if d[0] > 1e-6 or d[1] > 1e-4:
        sys.exit(f"{row['model']}: the accelerations differ by {d[0]:g} and {d[1]:g}: not the same model, not timed")


def chain3d_row(kind, n, rng, tmp, rounds):
    """The 3D chain (`kind` chain3d) or the colliding one (collide3d: r, k
    as `COLLIDE`) of n bodies at a seeded state, timed in the three tools."""
    angles = rng.uniform(-0.3, 0.3, (n, 3))
    v = rng.uniform(-0.3, 0.3, 3 * n)
    quats = [quaternion_xyz(*a) for a in angles]
    xml, mj_state, pin_state, rudy_state = (os.path.join(tmp, f) for f in
                                             (f"{kind}{n}.xml", f"m{kind}{n}.txt", f"p{kind}{n}.txt",
                                              f"c{kind}{n}.txt"))
    open(xml, "w").write(mjcf_chain(n))
    mj_q = [x for q in quats for x in q]
    pin_q = [x for q in quats for x in (q[1], q[2], q[3], q[0])]
    open(mj_state, "w").write(" ".join(repr(float(x)) for x in list(mj_q) + list(v)))
    open(pin_state, "w").write(" ".join(repr(float(x)) for x in list(pin_q) + list(v)))
    open(rudy_state, "w").write(" ".join(repr(float(x)) for x in list(angles.ravel()) + list(v)))
    extra = ["collide", *COLLIDE] if kind == "collide3d" else []
    tools = (
        ("mujoco", lambda c: [os.path.join(PEERS, "bench_mj"), xml, mj_state, "forward", str(c), "1", *extra]),
        ("pinocchio", lambda c: [os.path.join(PEERS, "bench_pin_chain"), str(n), "quat", pin_state, str(c), "1",
                                 *extra]),
        ("rudy", lambda c: [RUDY, kind, str(n), rudy_state, str(c), "1"]),
    )
    return timed_row(f"{kind}:{n}", tools, rounds)


def timed_row(model, tools, rounds, peers_to_rudy=lambda a: a):
    """Times the three tools (`tools`: (name, calls -> command)) round by
    round, about 50 ms a block, and checks their accelerations agree (the
    peers' through `peers_to_rudy`, into rudy's convention)."""
    calls = {}
    for name, cmd in tools:
        t, _ = run(cmd(2000))
        calls[name] = max(1000, int(0.05 / (t[0] * 1e-6)))
    times = {"mujoco": [], "pinocchio": [], "rudy": []}
    accelerations = {}
    for _ in range(rounds):
        for name, cmd in tools:
            t, a = run(cmd(calls[name]))
            times[name].extend(t)
            accelerations[name] = a
    rudy = accelerations["rudy"]
    scale = max(1.0, float(np.max(np.abs(rudy))))
    difference = {f"{peer}_vs_rudy": float(np.max(np.abs(peers_to_rudy(accelerations[peer]) - rudy))) / scale
                  for peer in ("mujoco", "pinocchio")}
    row = {
        "model": model,
        "rounds": rounds,
        "mujoco_mj_forward_us": statistics.median(times["mujoco"]),
        "pinocchio_aba_us": statistics.median(times["pinocchio"]),
        "rudy_rhs_us": statistics.median(times["rudy"]),
        "max_relative_acceleration_difference": difference,
    }
    agreement(row)
    return row


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    rng = np.random.default_rng(20261216)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in SIZES:
            q = np.concatenate([[rng.uniform(-0.3, 0.3)], rng.uniform(-0.3, 0.3, n)])
            v = rng.uniform(-0.3, 0.3, n + 1)
            xml, peer_state, rudy_state = (os.path.join(tmp, f) for f in (f"pend{n}.xml", f"s{n}.txt", f"r{n}.txt"))
            open(xml, "w").write(mjcf(n))
            open(peer_state, "w").write(" ".join(repr(float(x)) for x in np.concatenate([q, v])))
            open(rudy_state, "w").write(" ".join(repr(float(x)) for x in np.concatenate([to_absolute(q), to_absolute(v)])))
            tools = (
                ("mujoco", lambda c: [os.path.join(PEERS, "bench_mj"), xml, peer_state, "forward", str(c), "1"]),
                ("pinocchio", lambda c: [os.path.join(PEERS, "bench_pin"), str(n), peer_state, str(c), "1"]),
                ("rudy", lambda c: [RUDY, "pend", str(n), rudy_state, str(c), "1"]),
            )
            # The peers' relative accelerations as absolute ones. MuJoCo's
            # bodies carry 1e-9 rotational inertia, rudy's particles none:
            # agreement to about 1e-8 relative is the same dynamics.
            row = timed_row(f"pend:{n}", tools, rounds, to_absolute)
            rows.append(row)
            print(json.dumps(row), flush=True)
        # The 3D chain: rudy's body-fixed x-y-z angles relative to the parent
        # as the peers' joint quaternions (MuJoCo w x y z, Pinocchio x y z
        # w); the speeds, each joint's angular velocity in the child's axes,
        # are the same numbers in all three. Then the same chain with the
        # seed's collision springs (2 to 20 bodies).
        for kind, sizes in (("chain3d", SIZES), ("collide3d", [n for n in SIZES if 2 <= n <= 20])):
            for n in sizes:
                row = chain3d_row(kind, n, rng, tmp, rounds)
                rows.append(row)
                print(json.dumps(row), flush=True)
    print("| model | rudy rhs | MuJoCo mj_forward (C) | Pinocchio aba (C++) | max acceleration difference |", file=sys.stderr)
    print("|---|---|---|---|---|", file=sys.stderr)
    for r in rows:
        d = max(r["max_relative_acceleration_difference"].values())
        print(f"| {r['model']} | {r['rudy_rhs_us']:.3g} µs | {r['mujoco_mj_forward_us']:.3g} µs | "
              f"{r['pinocchio_aba_us']:.3g} µs | {d:.1e} |", file=sys.stderr)


if __name__ == "__main__":
    main()
