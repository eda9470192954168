"""MuJoCo's dynamics of the MJCF models in tests/reference/mjcf/, for rudy's
MJCF reader (tests/all/mjcf.rs): at seeded states, the smooth forward
dynamics (`qacc_smooth`: M⁻¹ of the applied, passive and bias forces, which
leaves out the constraints: contacts, joint and tendon limits, which rudy's
model does not have), the inverse dynamics (`mj_inverse` with constraints
disabled: `qfrc_inverse`) at seeded accelerations, and the mass matrix
(`mj_fullM`, armature included), and each geom's frame in the world
(`geom_xpos`, `geom_xmat`; planes and height fields left out) for the
visuals.

Everything is written in rudy's convention, converted here: a free joint's
quaternion `(x, y, z, w)` (MuJoCo's `(w, x, y, z)`), its velocity and force
in the body's axes (MuJoCo's in the world's; its acceleration then
`Rᵀ p'' - ω × v`), so the mass matrix is `Tᵀ M T` with `T` turning rudy's
speeds into MuJoCo's.

    python3 -m venv target/venv-peers && target/venv-peers/bin/pip install mujoco numpy
    target/venv-peers/bin/python tests/reference/make_mujoco.py
"""

import json
import os
from importlib.metadata import version

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def f2s(x):
    return repr(float(x))


def rows(m):
    return [[f2s(x) for x in row] for row in m]


def rotation(wxyz):
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, wxyz)
    return m.reshape(3, 3)


def reference(name):
    model = mujoco.MjModel.from_xml_path(os.path.join(HERE, "mjcf", name + ".xml"))
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    data = mujoco.MjData(model)
    rng = np.random.default_rng(20261222)
    free = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    points = []
    for _ in range(4):
        qpos = np.array(model.qpos0)
        for j in range(model.njnt):
            a = model.jnt_qposadr[j]
            if j in free:
                quat = rng.normal(size=4)
                qpos[a:a + 3] = rng.uniform(-1, 1, 3)
                qpos[a + 3:a + 7] = quat / np.linalg.norm(quat)
            else:
                qpos[a] = rng.uniform(-1, 1)
        ours_v, ours_tau, ours_a = (rng.uniform(-1, 1, model.nv) for _ in range(3))
        # T: rudy's speeds to MuJoCo's (a free joint's velocity turned).
        t = np.eye(model.nv)
        for j in free:
            a, d = model.jnt_qposadr[j], model.jnt_dofadr[j]
            t[d:d + 3, d:d + 3] = rotation(qpos[a + 3:a + 7])
        data.qpos[:] = qpos
        data.qvel[:] = t @ ours_v
        data.qfrc_applied[:] = np.linalg.solve(t.T, ours_tau)
        mujoco.mj_forward(model, data)
        qacc = np.array(data.qacc_smooth)
        # rudy's accelerations: d/dt (T⁻¹ v_mj) = T⁻¹ a_mj - Ṫ⁻¹ terms.
        acc = np.linalg.solve(t, qacc)
        for j in free:
            d = model.jnt_dofadr[j]
            w = ours_v[d + 3:d + 6]
            acc[d:d + 3] -= np.cross(w, ours_v[d:d + 3])
        shown = [g for g in range(model.ngeom)
                 if int(model.geom_type[g]) not in (int(mujoco.mjtGeom.mjGEOM_PLANE), int(mujoco.mjtGeom.mjGEOM_HFIELD))]
        geoms = [{"pos": [f2s(x) for x in data.geom_xpos[g]], "mat": [f2s(x) for x in data.geom_xmat[g]]}
                 for g in shown]
        m = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, m)
        mass = t.T @ m @ t
        # Inverse dynamics at rudy's accelerations ours_a.
        qacc_in = t @ ours_a
        for j in free:
            d = model.jnt_dofadr[j]
            w = ours_v[d + 3:d + 6]
            qacc_in[d:d + 3] = t[d:d + 3, d:d + 3] @ (ours_a[d:d + 3] + np.cross(w, ours_v[d:d + 3]))
        data.qacc[:] = qacc_in
        mujoco.mj_inverse(model, data)
        tau = t.T @ np.array(data.qfrc_inverse)
        q = []
        for j in range(model.njnt):
            a = model.jnt_qposadr[j]
            if j in free:
                q += list(qpos[a:a + 3]) + list(qpos[a + 4:a + 7]) + [qpos[a + 3]]
            else:
                q.append(qpos[a])
        points.append({
            "q": [f2s(x) for x in q], "v": [f2s(x) for x in ours_v], "tau": [f2s(x) for x in ours_tau],
            "a": [f2s(x) for x in ours_a], "forward": [f2s(x) for x in acc],
            "inverse": [f2s(x) for x in tau], "mass": rows(mass), "geoms": geoms,
        })
    neutral = []
    for j in range(model.njnt):
        a = model.jnt_qposadr[j]
        q0 = model.qpos0
        neutral += list(q0[a:a + 3]) + list(q0[a + 4:a + 7]) + [q0[a + 3]] if j in free else [q0[a]]
    return {
        "model": name,
        "source": f"tests/reference/mjcf/{name}.xml through mujoco.MjModel.from_xml_path",
        "versions": {"mujoco": version("mujoco"), "numpy": np.__version__},
        "joints": [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(model.njnt)],
        "body_mass": [f2s(x) for x in model.body_mass[1:]],
        "neutral": [f2s(x) for x in neutral],
        "points": points,
    }


def main():
    os.makedirs(os.path.join(HERE, "mujoco"), exist_ok=True)
    for name in ["humanoid", "features"]:
        with open(os.path.join(HERE, "mujoco", name + ".json"), "w") as f:
            json.dump(reference(name), f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
