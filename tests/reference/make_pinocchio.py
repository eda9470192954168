"""Pinocchio's dynamics of the URDF robots in tests/reference/urdf/, for
rudy's URDF reader (tests/all/urdf.rs): at seeded states, the forward
dynamics (`aba`, no torques; `q` holds each joint's angle or slide, a
continuous joint's configuration made its cosine and sine), the inverse dynamics (`rnea`) at seeded
accelerations, the joint-space inertia matrix (`crba`, made symmetric) and
the forward dynamics under seeded joint torques (`aba` with `tau`).
Pinocchio's gravity is (0, 0, -9.81), as URDF's.

For rudy's kinematic trees (`rudy::urdf::read_tree_file`), which apply the
file's joint damping, also: `aba` with `tau - damping v` and `rnea` plus
`damping v` (the damping as Pinocchio's reader reads it, `model.damping`),
and `computeABADerivatives` at that torque, `aba_joints_damped` with a
floating base's six forces zero (its `ddq_dv` less
`Minv diag(damping)`), and each `<visual>`'s frame in the world (the
link's frame, `framesForwardKinematics`, then the visual's origin). solo12 (a quadruped) and talos (a humanoid) are read
with a free-flyer root (`JointModelFreeFlyer()`, the joint `root_joint`):
their `q` starts with a position and a unit quaternion `(x, y, z, w)`.

    python3 -m venv target/venv-pin && target/venv-pin/bin/pip install pin numpy
    target/venv-pin/bin/python tests/reference/make_pinocchio.py
"""

import json
import os
import xml.etree.ElementTree as ET
from importlib.metadata import version

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))


def f2s(x):
    return repr(float(x))


FLOATING = ("solo12", "talos")


def visual_origins(path):
    """Each <visual>'s link and origin, by rudy's name for it (its `name`,
    else `<link>_<k>`); names given twice are left out."""
    out, seen = {}, set()
    for link in ET.parse(path).getroot().iter("link"):
        for k, visual in enumerate(link.findall("visual")):
            name = visual.get("name") or f"{link.get('name')}_{k}"
            origin = visual.find("origin")
            xyz = [float(x) for x in (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()]
            rpy = [float(x) for x in (origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split()]
            if name in seen:
                out.pop(name, None)
            seen.add(name)
            out[name] = (link.get("name"), pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz)))
    return out


def configuration(model, rng):
    """rudy's q (a continuous joint's angle, a free joint's position and unit
    quaternion) and Pinocchio's (the continuous joint's cos and sin)."""
    ours, theirs = [], []
    for j in model.joints[1:]:
        if j.nq == 7:
            quat = rng.normal(size=4)
            part = list(rng.uniform(-1.0, 1.0, 3)) + list(quat / np.linalg.norm(quat))
            ours += part
            theirs += part
        elif j.nq == 2:
            theta = rng.uniform(-1.0, 1.0)
            ours.append(theta)
            theirs += [np.cos(theta), np.sin(theta)]
        else:
            theta = rng.uniform(-1.0, 1.0)
            ours.append(theta)
            theirs.append(theta)
    return np.array(ours), np.array(theirs)


def reference(name):
    path = os.path.join(HERE, "urdf", name + ".urdf")
    floating = name in FLOATING
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer()) if floating else pin.buildModelFromUrdf(path)
    data = model.createData()
    visuals = visual_origins(path)
    rng = np.random.default_rng(20261222)
    points = []
    # Two states of the 38-speed humanoid keep its file small.
    for _ in range(2 if name == "talos" else 5):
        theta, q = configuration(model, rng)
        v = rng.uniform(-1.0, 1.0, model.nv)
        a = rng.uniform(-1.0, 1.0, model.nv)
        ddq = pin.aba(model, data, q, v, np.zeros(model.nv))
        tau = pin.rnea(model, data, q, v, a)
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        torque = rng.uniform(-1.0, 1.0, model.nv)
        ddq_torque = pin.aba(model, data, q, v, torque)
        damped = torque - model.damping * v
        ddq_damped = pin.aba(model, data, q, v, damped)
        # A floating base's six forces zero (unactuated), the joints' as above.
        joints_only = damped.copy()
        if floating:
            joints_only[:6] = 0.0
        ddq_joints = pin.aba(model, data, q, v, joints_only)
        ddq_dq, ddq_dv, minv = pin.computeABADerivatives(model, data, q, v, damped)
        minv = np.triu(minv) + np.triu(minv, 1).T
        ddq_dv = ddq_dv - minv @ np.diag(model.damping)
        rows = lambda m: [[f2s(x) for x in row] for row in m]
        pin.framesForwardKinematics(model, data, q)
        placed = {}
        for name, (link, origin) in visuals.items():
            frame = data.oMf[model.getFrameId(link)] * origin
            placed[name] = {"pos": [f2s(x) for x in frame.translation], "rot": rows(frame.rotation)}
        points.append({
            "visuals": placed,
            "aba_damped": [f2s(x) for x in ddq_damped],
            "aba_joints_damped": [f2s(x) for x in ddq_joints],
            "rnea_damped": [f2s(x) for x in tau + model.damping * v],
            "ddq_dq": rows(ddq_dq), "ddq_dv": rows(ddq_dv), "ddq_dtau": rows(minv),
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
        "floating": floating,
        "damping": [f2s(x) for x in model.damping],
        "points": points,
    }


def main():
    os.makedirs(os.path.join(HERE, "pinocchio"), exist_ok=True)
    for name in ["arm5", "ur5", "panda", *FLOATING]:
        with open(os.path.join(HERE, "pinocchio", name + ".json"), "w") as f:
            json.dump(reference(name), f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
