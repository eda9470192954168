"""Pinocchio's dynamics of the URDF robots in tests/reference/urdf/, for
rudy's URDF reader (tests/all/urdf.rs): at seeded states, the forward
dynamics (`aba`, no torques; `q` holds each joint's angle or slide, a
continuous joint's configuration made its cosine and sine), the inverse dynamics (`rnea`) at seeded
accelerations, the joint-space inertia matrix (`crba`, made symmetric) and
the forward dynamics under seeded joint torques (`aba` with `tau`).
Pinocchio's gravity is (0, 0, -9.81), as URDF's.

    python3 -m venv target/venv-pin && target/venv-pin/bin/pip install pin numpy
    target/venv-pin/bin/python tests/reference/make_pinocchio.py
"""

import json
import os
from importlib.metadata import version

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))


def f2s(x):
    return repr(float(x))


def reference(name):
    model = pin.buildModelFromUrdf(os.path.join(HERE, "urdf", name + ".urdf"))
    data = model.createData()
    rng = np.random.default_rng(20261222)
    points = []
    for _ in range(5):
        # One angle or slide per joint; a continuous joint's configuration
        # is (cos, sin) of its angle in Pinocchio.
        theta = rng.uniform(-1.0, 1.0, model.nv)
        q = np.concatenate([[np.cos(theta[j.idx_v]), np.sin(theta[j.idx_v])] if j.nq == 2 else [theta[j.idx_v]]
                            for j in model.joints[1:]])
        v = rng.uniform(-1.0, 1.0, model.nv)
        a = rng.uniform(-1.0, 1.0, model.nv)
        ddq = pin.aba(model, data, q, v, np.zeros(model.nv))
        tau = pin.rnea(model, data, q, v, a)
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        torque = rng.uniform(-1.0, 1.0, model.nv)
        ddq_torque = pin.aba(model, data, q, v, torque)
        points.append({
            "q": [f2s(x) for x in theta], "v": [f2s(x) for x in v], "a": [f2s(x) for x in a],
            "aba": [f2s(x) for x in ddq], "rnea": [f2s(x) for x in tau],
            "crba": [[f2s(x) for x in row] for row in m],
            "torque": [f2s(x) for x in torque], "aba_torque": [f2s(x) for x in ddq_torque],
        })
    return {
        "robot": name,
        "source": f"tests/reference/urdf/{name}.urdf through pinocchio.buildModelFromUrdf",
        "versions": {"pinocchio": version("pin"), "numpy": np.__version__},
        "gravity": [f2s(x) for x in model.gravity.linear],
        "joints": list(model.names)[1:],
        "points": points,
    }


def main():
    os.makedirs(os.path.join(HERE, "pinocchio"), exist_ok=True)
    for name in ["arm5", "ur5", "panda"]:
        with open(os.path.join(HERE, "pinocchio", name + ".json"), "w") as f:
            json.dump(reference(name), f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
