"""Robots from their files in Python (`rudy.read_robot`): the kinematic
trees of the URDF robots against Pinocchio and of MuJoCo's humanoid against
MuJoCo, the references rudy's Rust tests use (tests/reference/pinocchio,
tests/reference/mujoco; their scripts say how they were made)."""

import json
import os

import numpy as np
import pytest

import rudy

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "reference")


def reference(path):
    with open(os.path.join(ROOT, path)) as f:
        return json.load(f)


def floats(v):
    return np.array([float(x) for x in v])


def close(got, want):
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("name", ["ur5", "panda", "solo12", "talos"])
def test_urdf_robots_have_pinocchios_functions(name):
    pin = reference(f"pinocchio/{name}.json")
    robot = rudy.read_robot(os.path.join(ROOT, "urdf", name + ".urdf"), floating=pin["floating"])
    assert robot.joints == pin["joints"]
    for point in pin["points"][:2]:
        q, v, a, tau = (floats(point[k]) for k in ("q", "v", "a", "torque"))
        close(robot.aba(q, v, tau), floats(point["aba_damped"]))
        close(robot.rnea(q, v, a), floats(point["rnea_damped"]))
        close(robot.crba(q), np.array([floats(r) for r in point["crba"]]))
        dq, dv, dtau = robot.compute_aba_derivatives(q, v, tau)
        close(dq, np.array([floats(r) for r in point["ddq_dq"]]))
        close(dv, np.array([floats(r) for r in point["ddq_dv"]]))
        close(dtau, np.array([floats(r) for r in point["ddq_dtau"]]))
        dx = robot.rhs(np.concatenate([q, v]), 0.0, tau)
        close(dx[robot.nq:], floats(point["aba_damped"]))


def test_mjcf_humanoid_has_mujocos_dynamics_and_simulates():
    mj = reference("mujoco/humanoid.json")
    robot = rudy.read_robot(os.path.join(ROOT, "mjcf", "humanoid.xml"))
    assert robot.joints == mj["joints"]
    close(robot.neutral(), floats(mj["neutral"]))
    for point in mj["points"]:
        q, v, tau = floats(point["q"]), floats(point["v"]), floats(point["tau"])
        close(robot.aba(q, v, tau), floats(point["forward"]))
    x0 = np.concatenate([robot.neutral(), np.zeros(robot.nv)])
    states = robot.simulate(x0, np.linspace(0.0, 0.5, 6))
    assert states.shape == (6, robot.nq + robot.nv)
    # Free fall of the root with its joints springing: it drops.
    assert states[-1, 2] < x0[2] - 1.0


def test_bad_files_are_value_errors():
    with pytest.raises(ValueError, match="could not be read"):
        rudy.read_robot(os.path.join(ROOT, "urdf", "missing.urdf"))
