#!/usr/bin/env python3
"""Forward dynamics per call of the scale benchmarks' chains in Pinocchio
(`aba`) and MuJoCo (`mj_forward`), measured side by side on this machine
(BENCHMARKS.md, "Scale").

    python3 -m venv /tmp/peers
    /tmp/peers/bin/pip install pin mujoco numpy
    /tmp/peers/bin/python benches/compare/peers.py

The chains match rudy's families:

- `pend:n`: PyDy's n-link pendulum on a cart (`n_link_pendulum_on_cart`):
  a prismatic joint along x, then n revolute z joints, a unit point mass at
  each link's end one unit along the link (as bodies with 1e-9 rotational
  inertia: MuJoCo needs some), gravity along -y. The peers use relative
  joint angles, PyDy absolute ones: the same dynamics in other coordinates.
- `chain:n`: `n_body_pendulum_relative`: n bodies on spherical joints, each a unit
  mass with central inertia (0.05, 0.02, 0.05) half a unit along its y axis,
  the next joint one unit along it. Pinocchio: `JointModelSphericalZYX`
  (three Euler angles, as rudy's) and `JointModelSpherical` (a quaternion,
  its usual ball joint); MuJoCo: `ball` joints (a quaternion).

Each figure is the median of 7 repeats of a tight Python loop, minus the same
loop calling the function on an empty model (the per-call cost of the Python
binding, and for MuJoCo its timer callback), so what is left is the
library's own C/C++ cost. One JSON line per model on stdout.
"""

import json
import sys
import timeit

import mujoco
import numpy as np
import pinocchio as pin

DEFAULT = ([f"pend:{n}" for n in (1, 2, 5, 10, 20, 40)] + [f"chain:{n}" for n in (1, 2, 5, 10, 20)])
TINY = 1e-9
CHAIN_INERTIA = np.diag([0.05, 0.02, 0.05])


def per_call(f, number):
    f()
    times = timeit.repeat(f, number=number, repeat=7)
    return sorted(times)[3] / number * 1e6


def pinocchio_model(family, n, spherical=None):
    model = pin.Model()
    model.gravity = pin.Motion(np.array([0.0, -9.81, 0.0, 0.0, 0.0, 0.0]))
    if family == "pend":
        parent = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "cart")
        model.appendBodyToJoint(parent, pin.Inertia(1.0, np.zeros(3), np.eye(3) * TINY), pin.SE3.Identity())
        place = pin.SE3.Identity()
        for i in range(n):
            j = model.addJoint(parent, pin.JointModelRZ(), place, f"link{i}")
            model.appendBodyToJoint(j, pin.Inertia(1.0, np.array([1.0, 0.0, 0.0]), np.eye(3) * TINY),
                                    pin.SE3.Identity())
            parent, place = j, pin.SE3(np.eye(3), np.array([1.0, 0.0, 0.0]))
    else:
        parent, place = 0, pin.SE3.Identity()
        for i in range(n):
            joint = pin.JointModelSphericalZYX() if spherical == "zyx" else pin.JointModelSpherical()
            j = model.addJoint(parent, joint, place, f"ball{i}")
            model.appendBodyToJoint(j, pin.Inertia(1.0, np.array([0.0, 0.5, 0.0]), CHAIN_INERTIA), pin.SE3.Identity())
            parent, place = j, pin.SE3(np.eye(3), np.array([0.0, 1.0, 0.0]))
    return model


def pinocchio_time(model):
    data = model.createData()
    q = pin.neutral(model)
    rng = np.random.default_rng(1)
    q = pin.integrate(model, q, rng.uniform(-0.3, 0.3, model.nv))
    v = rng.uniform(-0.3, 0.3, model.nv)
    tau = np.zeros(model.nv)
    return per_call(lambda: pin.aba(model, data, q, v, tau), 20000), (model, data, q, v, tau)


def mjcf(family, n):
    head = ('<mujoco><option gravity="0 -9.81 0"><flag contact="disable"/></option>'
            '<worldbody>')
    if family == "pend":
        body = ('<body name="cart"><joint type="slide" axis="1 0 0"/>'
                f'<inertial pos="0 0 0" mass="1" diaginertia="{TINY} {TINY} {TINY}"/>')
        close = "</body>"
        for i in range(n):
            pos = "0 0 0" if i == 0 else "1 0 0"
            body += (f'<body pos="{pos}"><joint type="hinge" axis="0 0 1"/>'
                     f'<inertial pos="1 0 0" mass="1" diaginertia="{TINY} {TINY} {TINY}"/>')
            close += "</body>"
    else:
        body, close = "", ""
        for i in range(n):
            pos = "0 0 0" if i == 0 else "0 1 0"
            body += (f'<body pos="{pos}"><joint type="ball"/>'
                     '<inertial pos="0 0.5 0" mass="1" diaginertia="0.05 0.02 0.05"/>')
            close += "</body>"
    return head + body + close + "</worldbody></mujoco>"


def mujoco_time(xml):
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(1)
    d.qvel[:] = rng.uniform(-0.3, 0.3, m.nv)
    mujoco.mj_forward(m, d)
    return per_call(lambda: mujoco.mj_forward(m, d), 20000), (m, d)


def main():
    empty_pin = pin.Model()
    pin_overhead, _ = pinocchio_time(empty_pin)
    mj_overhead, _ = mujoco_time("<mujoco/>")
    print(json.dumps({"versions": {"pin": pin.__version__, "mujoco": mujoco.__version__, "numpy": np.__version__},
                      "python_overhead_us": {"pinocchio_aba": pin_overhead, "mujoco_mj_forward": mj_overhead}}),
          flush=True)
    for spec in sys.argv[1:] or DEFAULT:
        family, n = spec.split(":")
        n = int(n)
        out = {"model": spec}
        if family == "pend":
            t, (model, data, q, v, tau) = pinocchio_time(pinocchio_model(family, n))
            out["pinocchio_aba_us"] = t - pin_overhead
        else:
            t, _ = pinocchio_time(pinocchio_model(family, n, "zyx"))
            out["pinocchio_aba_zyx_us"] = t - pin_overhead
            t, _ = pinocchio_time(pinocchio_model(family, n, "quaternion"))
            out["pinocchio_aba_quaternion_us"] = t - pin_overhead
        t, (m, d) = mujoco_time(mjcf(family, n))
        out["mujoco_mj_forward_us"] = t - mj_overhead
        if family == "pend":
            # The two peers agree on the accelerations at the same state (a
            # check that the chains are the same).
            d.qpos[:] = q
            d.qvel[:] = v
            mujoco.mj_forward(m, d)
            a = pin.aba(model, data, q, v, tau)
            out["peers_max_qacc_difference"] = float(np.max(np.abs(a - d.qacc)))
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
