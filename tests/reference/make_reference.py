#!/usr/bin/env python
"""Generate external reference values for rudy's tests with PyDy / SymPy.

Run with a Python that has ``pydy==0.9.4 sympy==1.14.0 numpy scipy``::

    python3 -m venv target/venv-pydy
    target/venv-pydy/bin/pip install pydy==0.9.4 sympy==1.14.0 numpy scipy
    target/venv-pydy/bin/python tests/reference/make_reference.py

It writes, next to this script:

* ``sympy_dcm.json``  -- SymPy's direction cosine matrix and angular velocity
  conventions for ``orient_body_fixed``, ``orient_space_fixed``,
  ``orient_quaternion``, ``orient_axis`` and ``orient_explicit``.
* ``astrobee.json``   -- PyDy documentation example 1.11 (Astrobee).
* ``conical3.json``   -- PyDy documentation example 1.19 (three link conical
  pendulum).
* ``chaos_scene.json`` -- PyDy's visualization transforms of the chaos
  pendulum's scene (1.13.11) at three states.
* ``chaos_symbolic.json`` -- the chaos pendulum's (1.13) velocities, partial
  velocities, kinetic energy, mass matrix and forcing at seeded points.
* ``bicycle_fr.json`` -- SymPy's fr and frstar of the seed's bicycle (1.12)
  at the points of ``pydy/bicycle.json``.
* ``rocket_car.json`` -- the seed's rocket car (1.18): its extended Kane's
  equations two ways in SymPy, at seeded points.
* ``nbody2.json``     -- PyDy documentation example 1.20 (3D n-body pendulum)
  for n = 2, without collisions, as ``rudy::n_body_pendulum!`` writes it.

Arguments name the models to write (``nbody2``); none writes all.

The model files use the same layout as the shared PyDy references
(``tests/reference/pydy/*.json``).  Every float is stored as its Python
``repr()`` text so that it reads back bit for bit.
"""

import json
import os
import sys
from importlib.metadata import version

import numpy as np
import sympy as sm
import sympy.physics.mechanics as me
from pydy.codegen.ode_function_generators import generate_ode_function
from pydy.system import System
from scipy.integrate import odeint, solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
SEED = 20240601
N_POINTS = 5


# ---------------------------------------------------------------------------
# Small helpers
# ---------------------------------------------------------------------------

def f2s(x):
    """A number (Python, NumPy or SymPy) as exact repr() text of a float."""
    return repr(float(x))


def vec2s(v):
    return [f2s(x) for x in np.asarray(v, dtype=float).ravel()]


def mat2s(m):
    """A 2-D matrix as a list of rows of repr() strings."""
    a = np.asarray(m, dtype=float)
    return [[f2s(x) for x in row] for row in a]


def sympy_num(expr):
    """Evaluate a SymPy matrix that has only numbers left in it."""
    return np.array(sm.Matrix(expr).evalf(), dtype=float)


def write_json(name, data):
    path = os.path.join(HERE, name)
    with open(path, "w") as fh:
        json.dump(data, fh, indent=1)
        fh.write("\n")
    print("wrote", path)


def versions():
    return {p: version(p) for p in ("pydy", "sympy", "numpy", "scipy")} | {
        "python": sys.version.split()[0]}


# ---------------------------------------------------------------------------
# Part a) SymPy DCM conventions
# ---------------------------------------------------------------------------

ORDERS = ('XYZ', 'YZX', 'ZXY', 'XZY', 'ZYX', 'YXZ',
          'XYX', 'YZY', 'ZXZ', 'XZX', 'YXY', 'ZYZ')
ANGLES = (0.3, -0.7, 1.1)
ANGLE_RATES = (0.4, 0.5, -0.6)


def frame_numbers(N, B, coords, values, rates):
    """N.dcm(B) and B.ang_vel_in(N) (components in B) as floats.

    Derivatives are substituted first, then the coordinates (the other way
    round would turn Derivative(q(t), t) into Derivative(0.3, t) = 0).
    """
    t = me.dynamicsymbols._t
    d_subs = {c.diff(t): r for c, r in zip(coords, rates)}
    q_subs = dict(zip(coords, values))
    dcm = sympy_num(N.dcm(B).subs(q_subs))
    w = B.ang_vel_in(N).to_matrix(B)
    w = sympy_num(w.subs(d_subs).subs(q_subs)).ravel()
    return dcm, w


def make_dcm_reference():
    a, b, c = me.dynamicsymbols('a b c')
    out = {
        "generator": "sympy.physics.vector ReferenceFrame, see make_reference.py",
        "versions": versions(),
        "angles": {"a": f2s(ANGLES[0]), "b": f2s(ANGLES[1]), "c": f2s(ANGLES[2])},
        "angle_rates": {"ad": f2s(ANGLE_RATES[0]), "bd": f2s(ANGLE_RATES[1]),
                        "cd": f2s(ANGLE_RATES[2])},
        "layout": ("matrices are lists of rows; 'N_dcm_B' = N.dcm(B); "
                   "'ang_vel_B_in_N_in_B' = B.ang_vel_in(N).to_matrix(B), "
                   "i.e. the components along B.x, B.y, B.z"),
    }

    # Body fixed and space fixed rotations, all 12 orders each.
    for kind in ("body_fixed", "space_fixed"):
        table = {}
        for order in ORDERS:
            N = me.ReferenceFrame('N')
            B = me.ReferenceFrame('B')
            getattr(B, "orient_" + kind)(N, (a, b, c), order)
            dcm, w = frame_numbers(N, B, (a, b, c), ANGLES, ANGLE_RATES)
            table[order] = {"N_dcm_B": mat2s(dcm), "ang_vel_B_in_N_in_B": vec2s(w)}
        out[kind] = table

    # Which way does N.dcm(B) map?  Express B's unit vectors in N for the
    # body fixed XYZ case and compare with the columns/rows of N.dcm(B).
    N = me.ReferenceFrame('N')
    B = me.ReferenceFrame('B')
    B.orient_body_fixed(N, (a, b, c), 'XYZ')
    subs = dict(zip((a, b, c), ANGLES))
    n_dcm_b = sympy_num(N.dcm(B).subs(subs))
    b_dcm_n = sympy_num(B.dcm(N).subs(subs))
    units = {}
    for name, e in (("B.x", B.x), ("B.y", B.y), ("B.z", B.z)):
        units[name] = sympy_num(e.express(N).to_matrix(N).subs(subs)).ravel()
    cols = np.column_stack([units["B.x"], units["B.y"], units["B.z"]])
    assert np.allclose(cols, n_dcm_b, rtol=0, atol=1e-15), "columns check failed"
    assert np.allclose(b_dcm_n, n_dcm_b.T, rtol=0, atol=1e-15)
    # A vector given by components in B, mapped to components in N.
    vb = np.array([0.2, -1.3, 0.7])
    v = vb[0] * B.x + vb[1] * B.y + vb[2] * B.z
    vn = sympy_num(v.to_matrix(N).subs(subs)).ravel()
    assert np.allclose(n_dcm_b @ vb, vn, rtol=0, atol=1e-14)
    out["body_XYZ_unit_vectors_in_N"] = {k: vec2s(v) for k, v in units.items()}
    out["body_XYZ_mapping_check"] = {
        "v_components_in_B": vec2s(vb),
        "v_components_in_N": vec2s(vn),
        "note": "v_components_in_N == N_dcm_B @ v_components_in_B",
    }

    # Quaternion orientation.  q is normalised, q' is projected so that
    # d|q|^2/dt = 0 (q' <- q' - (q.q') q).
    qv = np.array([0.9, 0.2, -0.3, 0.25])
    qv = qv / np.linalg.norm(qv)
    qd = np.array([0.1, -0.2, 0.3, 0.05])
    qd = qd - qv.dot(qd) * qv
    qs = me.dynamicsymbols('q0:4')
    N = me.ReferenceFrame('N')
    B = me.ReferenceFrame('B')
    B.orient_quaternion(N, qs)
    dcm, w = frame_numbers(N, B, qs, qv, qd)
    out["quaternion"] = {
        "call": "B.orient_quaternion(N, (q0, q1, q2, q3)), q0 is the scalar part",
        "q": vec2s(qv), "qd": vec2s(qd),
        "N_dcm_B": mat2s(dcm), "ang_vel_B_in_N_in_B": vec2s(w),
    }

    # Simple rotation about a fixed axis (fixed in N, and in B too).
    axis = np.array([0.3, -0.5, 0.8])
    axis = axis / np.linalg.norm(axis)
    theta = me.dynamicsymbols('theta')
    N = me.ReferenceFrame('N')
    B = me.ReferenceFrame('B')
    B.orient_axis(N, axis[0] * N.x + axis[1] * N.y + axis[2] * N.z, theta)
    dcm, w = frame_numbers(N, B, (theta,), (0.9,), (0.7,))
    out["axis"] = {
        "call": "B.orient_axis(N, ax*N.x + ay*N.y + az*N.z, theta)",
        "axis_in_N": vec2s(axis), "angle": f2s(0.9), "angle_rate": f2s(0.7),
        "N_dcm_B": mat2s(dcm), "ang_vel_B_in_N_in_B": vec2s(w),
    }

    # Explicit DCM: which matrix does orient_explicit's argument become?
    M = sm.Matrix(n_dcm_b)  # the body fixed XYZ N.dcm(B) from above
    N = me.ReferenceFrame('N')
    B = me.ReferenceFrame('B')
    B.orient_explicit(N, M)
    e_n_dcm_b = sympy_num(N.dcm(B))
    e_b_dcm_n = sympy_num(B.dcm(N))
    assert np.array_equal(e_n_dcm_b, n_dcm_b), "orient_explicit: expected N.dcm(B) == M"
    out["explicit"] = {
        "call": "B.orient_explicit(N, M) with M = body_fixed['XYZ']['N_dcm_B']",
        "M": mat2s(n_dcm_b),
        "N_dcm_B": mat2s(e_n_dcm_b),
        "B_dcm_N": mat2s(e_b_dcm_n),
        "relation": "N.dcm(B) == M and B.dcm(N) == M.T",
    }

    out["convention"] = (
        "N.dcm(B) maps components in B to components in N: "
        "[v]_N = N.dcm(B) [v]_B, so the columns of N.dcm(B) are B.x, B.y, B.z "
        "expressed in N (see body_XYZ_unit_vectors_in_N), and B.dcm(N) = "
        "N.dcm(B).T maps N-components to B-components. "
        "B.orient_explicit(N, M) sets N.dcm(B) = M (B.dcm(N) = M.T). "
        "Body fixed order 'XYZ' with angles (a, b, c) gives "
        "N.dcm(B) = Rx(a) Ry(b) Rz(c); space fixed 'XYZ' gives "
        "N.dcm(B) = Rz(c) Ry(b) Rx(a), where Rx, Ry, Rz are the usual "
        "active rotation matrices (Rz(t) = [[cos t, -sin t, 0], "
        "[sin t, cos t, 0], [0, 0, 1]])."
    )
    check_rotation_products(out)
    return out


def check_rotation_products(out):
    """Assert the Rx Ry Rz statements made in the 'convention' text."""
    def rot(axis, t):
        c, s = np.cos(t), np.sin(t)
        i = "XYZ".index(axis)
        r = np.eye(3)
        j, k = (i + 1) % 3, (i + 2) % 3
        r[j, j], r[j, k], r[k, j], r[k, k] = c, -s, s, c
        return r
    for order in ORDERS:
        r = [rot(ax, t) for ax, t in zip(order, ANGLES)]
        body = np.array(out["body_fixed"][order]["N_dcm_B"], dtype=float)
        space = np.array(out["space_fixed"][order]["N_dcm_B"], dtype=float)
        assert np.allclose(body, r[0] @ r[1] @ r[2], atol=1e-14), order
        assert np.allclose(space, r[2] @ r[1] @ r[0], atol=1e-14), order


# ---------------------------------------------------------------------------
# Part b) models, copied from the PyDy documentation
# ---------------------------------------------------------------------------

def astrobee():
    """PyDy docs 1.11 (Astrobee), as written there."""
    ISS = me.ReferenceFrame('N')  # ISS RF
    B = me.ReferenceFrame('B')  # body RF
    q1, q2, q3 = me.dynamicsymbols('q1:4')  # attitude coordinates (Euler angles)
    B.orient(ISS, 'Body', (q1, q2, q3), 'xyz')  # body RF

    O = me.Point('O')  # fixed point in the ISS
    O.set_vel(ISS, 0)
    x, y, z = me.dynamicsymbols('x, y, z')  # translation coordinates
    C = O.locatenew('C', x * ISS.x + y * ISS.y + z * ISS.z)  # Astrobee's CM

    ux = me.dynamicsymbols('u_x')
    uy = me.dynamicsymbols('u_y')
    uz = me.dynamicsymbols('u_z')
    u1 = me.dynamicsymbols('u_1')
    u2 = me.dynamicsymbols('u_2')
    u3 = me.dynamicsymbols('u_3')
    z1 = sm.Eq(ux, x.diff())
    z2 = sm.Eq(uy, y.diff())
    z3 = sm.Eq(uz, z.diff())
    z4 = sm.Eq(u1, q1.diff())
    z5 = sm.Eq(u2, q2.diff())
    z6 = sm.Eq(u3, q3.diff())
    u = sm.solve([z1, z2, z3, z4, z5, z6],
                 x.diff(), y.diff(), z.diff(), q1.diff(), q2.diff(), q3.diff())

    C.set_vel(ISS, C.pos_from(O).dt(ISS).subs(u))
    B.set_ang_vel(ISS, B.ang_vel_in(ISS).subs(u))

    m = sm.symbols('m')  # Astrobee mass
    Ix, Iy, Iz = sm.symbols('I_x, I_y, I_z')  # principal moments of inertia
    I = me.inertia(B, Ix, Iy, Iz)  # inertia dyadic

    Fx_mag, Fy_mag, Fz_mag = me.dynamicsymbols('Fmag_x, Fmag_y, Fmag_z')
    Fx = Fx_mag * ISS.x
    Fy = Fy_mag * ISS.y
    Fz = Fz_mag * ISS.z
    T1_mag, T2_mag, T3_mag = me.dynamicsymbols('Tmag_1, Tmag_2, Tmag_3')
    T1 = T1_mag * B.x
    T2 = T2_mag * B.y
    T3 = T3_mag * B.z

    kdes = [z1.rhs - z1.lhs, z2.rhs - z2.lhs, z3.rhs - z3.lhs,
            z4.rhs - z4.lhs, z5.rhs - z5.lhs, z6.rhs - z6.lhs]
    body = me.RigidBody('body', C, B, m, (I, C))
    bodies = [body]
    loads = [(C, Fx), (C, Fy), (C, Fz), (B, T1), (B, T2), (B, T3)]
    kane = me.KanesMethod(ISS, (x, y, z, q1, q2, q3),
                          (ux, uy, uz, u1, u2, u3), kd_eqs=kdes)
    fr, frstar = kane.kanes_equations(bodies, loads=loads)

    # Doc's simulation set-up (1.11.9); the span is 0..10 s here, not 0..50 s.
    doc_constants = {Ix: 0.1083, Iy: 0.1083, Iz: 0.1083, m: 7}
    doc_initial = {x: 0.0, y: 0.0, z: 0.0, q1: 0.0, q2: 0.0, q3: 0.0,
                   ux: 0.2, uy: 0.0, uz: 0.0, u1: 0.0, u2: 0.0, u3: 0.5}
    doc_specifieds = {Fx_mag: 0.0, Fy_mag: 0.0, Fz_mag: 0.0,
                      T1_mag: 0.0, T2_mag: 0.0, T3_mag: 0.0}

    # Doc's linearization (1.11.11), with the doc's M1/C1/K1 typos read as
    # Ml/Cl/Kl.
    f = fr + frstar
    V = {x: 0.0, y: 0.0, z: 0.0, q1: 0.0, q2: 0.0, q3: 0.0,
         ux: 0.0, uy: 0.0, uz: 0.0, u1: 0.0, u2: 0.0, u3: 0.0,
         Fx_mag: 0.0, Fy_mag: 0.0, Fz_mag: 0.0,
         T1_mag: 0.0, T2_mag: 0.0, T3_mag: 0.0}
    us = sm.Matrix([ux, uy, uz, u1, u2, u3])
    us_diff = sm.Matrix([ux.diff(), uy.diff(), uz.diff(),
                         u1.diff(), u2.diff(), u3.diff()])
    qs = sm.Matrix([x, y, z, q1, q2, q3])
    rs = sm.Matrix([Fx_mag, Fy_mag, Fz_mag, T1_mag, T2_mag, T3_mag])
    Ml = f.jacobian(us_diff).subs(doc_constants).subs(V)
    Cl = f.jacobian(us).subs(V)
    Kl = f.jacobian(qs).subs(V)
    H1 = -f.jacobian(rs).subs(V)
    A = sm.Matrix([[(-Ml.inv() * Cl), (-Ml.inv() * Kl)],
                   [(sm.eye(6)), sm.zeros(6, 6)]])
    Bl = sm.Matrix([[Ml.inv() * H1], [sm.zeros(6, 6)]])
    A = sm.simplify(A.subs(doc_constants))
    Bl = Bl.subs(doc_constants)
    # Anything other than numbers left (e.g. u' terms) would be a surprise.
    assert not A.free_symbols and not A.atoms(sm.Derivative), A
    assert not Bl.free_symbols and not Bl.atoms(sm.Derivative), Bl
    linearization = {
        "source": "PyDy docs 1.11.11: f = fr + frstar; Ml = df/du', Cl = df/du, "
                  "Kl = df/dq, H1 = -df/dr at V (all zero); "
                  "A = [[-Ml^-1 Cl, -Ml^-1 Kl], [I6, 0]], B = [[Ml^-1 H1], [0]]",
        "state_order": [str(s) for s in list(us) + list(qs)],
        "input_order": [str(s) for s in rs],
        "constants": {str(k): f2s(v) for k, v in doc_constants.items()},
        "operating_point": "all coordinates, speeds and specifieds zero",
        "A": mat2s(sympy_num(A)),
        "B": mat2s(sympy_num(Bl)),
    }

    return {
        "model": "astrobee",
        "source": "PyDy documentation 1.11 (Astrobee)",
        "kane": kane,
        "doc": {"constants": doc_constants, "initial": doc_initial,
                "specifieds": doc_specifieds, "t_end": 10.0},
        # Not in the doc: the doc's run is a uniform spin about B.z with
        # equal inertias (q3 = 0.5 t, x = 0.2 t), which exercises little, so
        # also record a tumbling run with unequal inertias and constant loads
        # (chosen so that |q2| stays below 0.25, far from the XYZ Euler angle
        # singularity at q2 = +-pi/2).
        "extra_trajectories": {"trajectory_tumbling": {
            "description": ("not from the doc: unequal inertias, all three "
                            "body rates nonzero, constant forces and torques"),
            "constants": {Ix: 0.1083, Iy: 0.15, Iz: 0.2, m: 7.0},
            "initial": {x: 0.0, y: 0.0, z: 0.0, q1: 0.1, q2: -0.2, q3: 0.3,
                        ux: 0.2, uy: -0.1, uz: 0.05,
                        u1: 0.2, u2: -0.1, u3: 0.4},
            "specifieds": {Fx_mag: 0.1, Fy_mag: -0.05, Fz_mag: 0.02,
                           T1_mag: -0.002, T2_mag: 0.002, T3_mag: 0.003},
            "t_end": 10.0,
        }},
        "extra": {"linearization": linearization},
        "g": None,
    }


def conical3():
    """PyDy docs 1.19 (three link conical pendulum), as written there.

    The doc's text shows the base point and the param_syms loop garbled
    ('0' for the point O, '1' for the lengths l); they are read as O and l.
    """
    n = 3
    alpha = me.dynamicsymbols('alpha:{}'.format(n))
    beta = me.dynamicsymbols('beta:{}'.format(n))
    omega = me.dynamicsymbols('omega:{}'.format(n))
    delta = me.dynamicsymbols('delta:{}'.format(n))
    m_bob = sm.symbols('m:{}'.format(n))
    l = sm.symbols('l:{}'.format(n))
    m_link = sm.symbols('M:{}'.format(n))
    Ixx = sm.symbols('Ixx:{}'.format(n))
    Iyy = sm.symbols('Iyy:{}'.format(n))
    Izz = sm.symbols('Izz:{}'.format(n))
    g = sm.symbols('g')

    I = me.ReferenceFrame('I')
    A = me.ReferenceFrame('A')
    A.orient(I, 'Space', [alpha[0], beta[0], 0], 'ZXY')
    B = me.ReferenceFrame('B')
    B.orient(A, 'Space', [alpha[1], beta[1], 0], 'ZXY')
    C = me.ReferenceFrame('C')
    C.orient(B, 'Space', [alpha[2], beta[2], 0], 'ZXY')

    kinematic_differentials = []
    for i in range(n):
        kinematic_differentials.append(omega[i] - alpha[i].diff())
        kinematic_differentials.append(delta[i] - beta[i].diff())

    # As in the doc: each angular velocity is set relative to I.
    A.set_ang_vel(I, omega[0] * I.z + delta[0] * I.x)
    B.set_ang_vel(I, omega[1] * I.z + delta[1] * I.x)
    C.set_ang_vel(I, omega[2] * I.z + delta[2] * I.x)

    O = me.Point('O')
    O.set_vel(I, 0)
    P1 = O.locatenew('P1', -l[0] * A.y)
    P2 = P1.locatenew('P2', -l[1] * B.y)
    P3 = P2.locatenew('P3', -l[2] * C.y)
    P1.v2pt_theory(O, I, A)
    P2.v2pt_theory(P1, I, B)
    P3.v2pt_theory(P2, I, C)
    points = [P1, P2, P3]

    Pa1 = me.Particle('Pa1', points[0], m_bob[0])
    Pa2 = me.Particle('Pa2', points[1], m_bob[1])
    Pa3 = me.Particle('Pa3', points[2], m_bob[2])
    particles = [Pa1, Pa2, Pa3]

    P_link1 = O.locatenew('P_link1', -l[0] / 2 * A.y)
    P_link2 = P1.locatenew('P_link2', -l[1] / 2 * B.y)
    P_link3 = P2.locatenew('P_link3', -l[2] / 2 * C.y)
    P_link1.v2pt_theory(O, I, A)
    P_link2.v2pt_theory(P1, I, B)
    P_link3.v2pt_theory(P2, I, C)

    inertia_link1 = (me.inertia(A, Ixx[0], Iyy[0], Izz[0]), P_link1)
    inertia_link2 = (me.inertia(B, Ixx[1], Iyy[1], Izz[1]), P_link2)
    inertia_link3 = (me.inertia(C, Ixx[2], Iyy[2], Izz[2]), P_link3)
    link1 = me.RigidBody('link1', P_link1, A, m_link[0], inertia_link1)
    link2 = me.RigidBody('link2', P_link2, B, m_link[1], inertia_link2)
    link3 = me.RigidBody('link3', P_link3, C, m_link[2], inertia_link3)
    links = [link1, link2, link3]

    forces = []
    for particle in particles:
        forces.append((particle.point, -particle.mass * g * I.y))
    for link in links:
        forces.append((link.masscenter, -link.mass * g * I.y))

    total_system = links + particles
    q = alpha + beta
    u = omega + delta
    kane = me.KanesMethod(I, q_ind=q, u_ind=u, kd_eqs=kinematic_differentials)
    fr, frstar = kane.kanes_equations(total_system, loads=forces)

    # The doc's numerical values (1.19.2).
    param_syms = []
    for par_seq in [l, m_bob, m_link, Ixx, Iyy, Izz, (g,)]:
        param_syms += list(par_seq)
    link_length = 10.0  # meters
    link_mass = 10.0  # kg
    link_radius = 0.5  # meters
    link_ixx = 1.0 / 12.0 * link_mass * (3.0 * link_radius**2 + link_length**2)
    link_iyy = link_mass * link_radius**2
    link_izz = link_ixx
    particle_mass = 5.0  # kg
    param_vals = [link_length for _ in l] + \
        [particle_mass for _ in m_bob] + \
        [link_mass for _ in m_link] + \
        [link_ixx for _ in list(Ixx)] + \
        [link_iyy for _ in list(Iyy)] + \
        [link_izz for _ in list(Izz)] + \
        [9.8]
    x0 = np.hstack((np.ones(6) * np.radians(10.0), np.zeros(6)))

    return {
        "model": "conical3",
        "source": "PyDy documentation 1.19 (three link conical pendulum)",
        "kane": kane,
        "doc": {"constants": dict(zip(param_syms, param_vals)),
                "initial": dict(zip(q + u, x0)),
                "specifieds": {}, "t_end": 10.0},
        "extra": {},
        "g": g,
    }


def nbody_kane(n):
    """The seed's 3D n-body pendulum (1.20) without collisions, as rudy's
    `n_body_pendulum!` writes it: body-fixed '123' angles relative to the
    parent, speeds the angular velocity relative to the parent in the
    child's axes. Returns the KanesMethod (equations formed), q, u and the
    constants (g, m, l, iXX, iYY, iZZ). `benches/compare/pydy_scaling.py`
    uses it too."""
    q = me.dynamicsymbols('q0:{}'.format(3 * n))
    u = me.dynamicsymbols('u0:{}'.format(3 * n))
    g, m, l, iXX, iYY, iZZ = sm.symbols('g m l iXX iYY iZZ')
    N = me.ReferenceFrame('N')
    joint = me.Point('P0')
    joint.set_vel(N, 0)
    parent = N
    kd, bodies = [], []
    for i in range(n):
        A = me.ReferenceFrame('A{}'.format(i))
        A.orient_body_fixed(parent, (q[3 * i], q[3 * i + 1], q[3 * i + 2]), '123')
        rel = A.ang_vel_in(parent)
        kd += [u[3 * i + k] - rel.dot(uv) for k, uv in enumerate((A.x, A.y, A.z))]
        A.set_ang_vel(parent, u[3 * i] * A.x + u[3 * i + 1] * A.y + u[3 * i + 2] * A.z)
        center = joint.locatenew('G{}'.format(i), l / 2 * A.y)
        center.v2pt_theory(joint, N, A)
        bodies.append(me.RigidBody('B{}'.format(i), center, A, m, (me.inertia(A, iXX, iYY, iZZ), center)))
        end = joint.locatenew('P{}'.format(i + 1), l * A.y)
        end.v2pt_theory(joint, N, A)
        parent, joint = A, end
    loads = [(b.masscenter, -m * g * N.y) for b in bodies]
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    kane.kanes_equations(bodies, loads=loads)
    return kane, q, u, (g, m, l, iXX, iYY, iZZ)


def nbody2():
    """`nbody_kane(2)` with the reference's constants and initial state."""
    kane, q, u, (g, m, l, iXX, iYY, iZZ) = nbody_kane(2)
    constants = {g: 9.81, m: 1.0, l: 1.0, iXX: 0.05, iYY: 0.02, iZZ: 0.05}
    x0 = [0.3, 0.1, 0.8, -0.2, 0.4, 0.5] + [0.0, 1.0, 0.0, 0.5, 0.0, -0.3]
    return {
        "model": "nbody2",
        "source": "PyDy documentation 1.20 (3D n-body pendulum), n = 2, no collisions; "
                  "speeds relative to the parent in the child's axes",
        "kane": kane,
        "doc": {"constants": constants, "initial": dict(zip(list(q) + list(u), x0)),
                "specifieds": {}, "t_end": 2.0},
        "extra": {},
        "g": g,
    }


def nbody_seed(n):
    """The seed's 3D n-body pendulum (1.20) as the seed writes it: body-fixed
    '123' angles of each rod relative to the previous one, speeds the rod's
    angular velocity in N expressed in its own axes (`set_ang_vel(N, ..)`),
    rods of length 1 with the ball's centre at the middle, a red dot of mass
    m1 on each ball at r along its z axis, weights, and the balls' collision
    springs k (2r - d) Heaviside(2r - d) between every pair. The seed's `l`
    and `reibung` appear in no equation and are left out. Returns the
    KanesMethod (equations formed), q, u, the constants, and the energies."""
    m, m1, g, r, k = sm.symbols('m m1 g r k')
    iXX, iYY, iZZ = sm.symbols('iXX iYY iZZ')
    q, u, A, Dmc, P, punkt = [], [], [], [], [], []
    for i in range(n):
        for j in ('x', 'y', 'z'):
            q.append(me.dynamicsymbols('q' + j + str(i)))
            u.append(me.dynamicsymbols('u' + j + str(i)))
        A.append(me.ReferenceFrame('A' + str(i)))
        Dmc.append(me.Point('Dmc' + str(i)))
        P.append(me.Point('P' + str(i)))
        punkt.append(me.Point('punkt' + str(i)))
    N = me.ReferenceFrame('N')
    P0 = me.Point('P0')
    rot, rot1 = [], []
    A[0].orient_body_fixed(N, (q[0], q[1], q[2]), '123')
    rot.append(A[0].ang_vel_in(N))
    A[0].set_ang_vel(N, u[0] * A[0].x + u[1] * A[0].y + u[2] * A[0].z)
    rot1.append(A[0].ang_vel_in(N))
    for i in range(1, n):
        A[i].orient_body_fixed(A[i - 1], (q[3 * i], q[3 * i + 1], q[3 * i + 2]), '123')
        rot.append(A[i].ang_vel_in(N))
        A[i].set_ang_vel(N, u[3 * i] * A[i].x + u[3 * i + 1] * A[i].y + u[3 * i + 2] * A[i].z)
        rot1.append(A[i].ang_vel_in(N))
    P[0].set_pos(P0, 0)
    P[0].set_vel(N, 0)
    Dmc[0].set_pos(P[0], sm.S(1) / 2 * A[0].y)
    Dmc[0].v2pt_theory(P[0], N, A[0])
    punkt[0].set_pos(Dmc[0], r * A[0].z)
    punkt[0].v2pt_theory(Dmc[0], N, A[0])
    for i in range(1, n):
        P[i].set_pos(P[i - 1], 1 * A[i - 1].y)
        P[i].v2pt_theory(P[i - 1], N, A[i - 1])
        Dmc[i].set_pos(P[i], sm.S(1) / 2 * A[i].y)
        Dmc[i].v2pt_theory(P[i], N, A[i])
        punkt[i].set_pos(Dmc[i], r * A[i].z)
        punkt[i].v2pt_theory(Dmc[i], N, A[i])
    bodies = []
    for i in range(n):
        inertia = me.inertia(A[i], iXX, iYY, iZZ)
        bodies.append(me.RigidBody('body' + str(i), Dmc[i], A[i], m, (inertia, Dmc[i])))
        bodies.append(me.Particle('punct' + str(i), punkt[i], m1))
    forces = [(Dmc[i], -m * g * N.y) for i in range(n)] + [(punkt[i], -m1 * g * N.y) for i in range(n)]
    spring = sm.S(0)
    for i in range(n):
        for j in range(i + 1, n):
            aa = Dmc[j].pos_from(Dmc[i])
            bb = aa.magnitude()
            aa = aa.normalize()
            forces.append((Dmc[j], k * (2 * r - bb) * aa * sm.Heaviside(2 * r - bb)))
            forces.append((Dmc[i], -k * (2 * r - bb) * aa * sm.Heaviside(2 * r - bb)))
            spring += sm.S(1) / 2 * k * (2 * r - bb) ** 2 * sm.Heaviside(2 * r - bb)
    kd = []
    for i in range(n):
        for uv in A[i]:
            kd.append(me.dot(rot[i] - rot1[i], uv))
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    kane.kanes_equations(bodies, forces)
    potential = (sum(m * g * me.dot(Dmc[i].pos_from(P[0]), N.y) for i in range(n))
                 + sum(m1 * g * me.dot(punkt[i].pos_from(P[0]), N.y) for i in range(n)))
    kinetic = sum(b.kinetic_energy(N) for b in bodies)
    return kane, q, u, (m, m1, g, r, iXX, iYY, iZZ, k), (kinetic, potential, spring)


def nbody_seed3():
    """`nbody_seed(3)` with the seed's values: its initial state (the first
    rod deflected 0.2 rad about each axis, the others straight: relative
    angles exactly zero), its constants and its end time, 2 s."""
    kane, q, u, (m, m1, g, r, iXX, iYY, iZZ, k), energies = nbody_seed(3)
    r1, mass = 1.5, 1.0
    inertia = 2.0 / 5.0 * mass * r1 ** 2
    constants = {m: mass, m1: mass / 5.0, g: 9.8, r: r1, iXX: inertia, iYY: inertia, iZZ: inertia, k: 1000.0}
    y0 = [0.2, 0.2, 0.2] + [0.0, 0.0, 0.0] * 2 + [0.0, 7.5, 0.0] + [0.0, 7.5, 0.0] * 2
    initial = dict(zip(list(q) + list(u), y0))
    # The seed's own numbers at its initial state: rhs, and the energies.
    states = list(q) + list(u)
    params = sorted(constants, key=str)
    subs = {**initial, **constants}
    mm = np.asarray(kane.mass_matrix_full.subs(subs).evalf(), float)
    ff = np.asarray(kane.forcing_full.subs(subs).evalf(), float).ravel()
    kinetic, potential, spring = (float(e.subs(subs).evalf()) for e in energies)
    # A nudge of 1e-9 rad on every relative angle: the kinematics near zero,
    # evaluated in exact arithmetic first (evalf at 30 digits).
    nudged = list(y0)
    for i in range(3, 9):
        nudged[i] = 1e-9
    subs_n = {**dict(zip(states, [sm.Float(v, 30) for v in nudged])), **constants}
    mm_n = np.asarray(kane.mass_matrix_full.subs(subs_n).evalf(30), float)
    ff_n = np.asarray(kane.forcing_full.subs(subs_n).evalf(30), float).ravel()
    return {
        "model": "nbody_seed3",
        "source": "PyDy documentation 1.20 (3D n-body pendulum), n = 3, as the seed writes it "
                  "(speeds: each rod's angular velocity in N in its own axes; collision springs; red dots)",
        "kane": kane,
        "doc": {"constants": constants, "initial": initial, "specifieds": {}, "t_end": 2.0},
        "extra": {
            "seed_initial_state": {
                "state": vec2s(y0),
                "constants": {str(c): f2s(constants[c]) for c in params},
                "rhs": vec2s(np.linalg.solve(mm, ff)),
                "kinetic_energy": f2s(kinetic),
                "potential_energy": f2s(potential),
                "spring_energy": f2s(spring),
                "order": [str(s) for s in states],
            },
            "nudged_state": {
                "description": "the seed's initial state with every relative angle (bodies 1, 2) 1e-9 rad",
                "state": vec2s(nudged),
                "rhs": vec2s(np.linalg.solve(mm_n, ff_n)),
            },
        },
        "g": g,
    }


def body_fixed_xyz_kinematics(q, u):
    """u = the body-fixed 'xyz' angles' angular velocity in the body's axes
    (the kinematics of rudy's tree tests), as kd_eqs."""
    t = me.dynamicsymbols._t
    a, b, c = (qi.diff(t) for qi in q)
    return [u[0] - (sm.cos(q[1]) * sm.cos(q[2]) * a + sm.sin(q[2]) * b),
            u[1] - (-sm.cos(q[1]) * sm.sin(q[2]) * a + sm.cos(q[2]) * b),
            u[2] - (sm.sin(q[1]) * a + c)]


def slider_tree():
    """A tree with sliding joints (rudy's `tests/all/recursive_joints.rs`,
    `slider_tree!`): a cart on a rail along N.x (q0), a link hinged to it
    about z (q1), a slider along the link (q2) with a spring k and damper c
    in its joint, a ball-jointed body on the slider (body-fixed 'xyz' angles
    q3..q5, speeds its angular velocity relative to the slider in its own
    axes), a motor torque T between cart and link, a damper c on the cart,
    gravity -g N.y."""
    g, mc, m, l, k, c, i1, i2, i3 = sm.symbols('g mc m l k c i1 i2 i3')
    T = me.dynamicsymbols('T')
    q = me.dynamicsymbols('q0:6')
    u = me.dynamicsymbols('u0:6')
    t = me.dynamicsymbols._t
    N = me.ReferenceFrame('N')
    O = me.Point('O')
    O.set_vel(N, 0)
    C = N.orientnew('C', 'Axis', (0, N.z))
    P = O.locatenew('P', q[0] * N.x)
    P.set_vel(N, u[0] * N.x)
    A = C.orientnew('A', 'Axis', (q[1], C.z))
    A.set_ang_vel(C, u[1] * C.z)
    G = P.locatenew('G', l / 2 * A.y)
    G.v2pt_theory(P, N, A)
    S = A.orientnew('S', 'Axis', (0, A.z))
    Q = P.locatenew('Q', q[2] * A.y)
    Q.set_vel(A, u[2] * A.y)
    Q.v1pt_theory(P, N, A)
    B = me.ReferenceFrame('B')
    B.orient_body_fixed(S, (q[3], q[4], q[5]), 'xyz')
    B.set_ang_vel(S, u[3] * B.x + u[4] * B.y + u[5] * B.z)
    H = Q.locatenew('H', l / 3 * B.y + l / 7 * B.x)
    H.v2pt_theory(Q, N, B)
    bodies = [
        me.RigidBody('cart', P, C, mc, (me.inertia(C, i1, i2, i3), P)),
        me.RigidBody('link', G, A, m, (me.inertia(A, i1, i2, i1), G)),
        me.RigidBody('slider', Q, S, m / 2, (me.inertia(S, i2, i1, i3), Q)),
        me.RigidBody('ball', H, B, m, (me.inertia(B, i1, i3, i2, i3 / 5, 0, 0), H)),
    ]
    spring = -(k * q[2] + c * u[2]) * A.y
    loads = [(pt, -b.mass * g * N.y) for b, pt in zip(bodies, (P, G, Q, H))]
    loads += [(Q, spring), (P, -spring), (A, T * A.z), (C, -T * A.z), (P, -c * u[0] * N.x)]
    kd = [u[i] - q[i].diff(t) for i in range(3)] + body_fixed_xyz_kinematics(q[3:], u[3:])
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    kane.kanes_equations(bodies, loads)
    values = {g: 9.81, mc: 2.0, m: 1.0, l: 1.2, k: 30.0, c: 0.4, i1: 0.07, i2: 0.03, i3: 0.05}
    y0 = [0.1, 0.5, 0.3, 0.2, -0.3, 0.1, 0.0, 0.5, -0.4, 1.0, 0.2, -0.7]
    return {
        "model": "slider_tree",
        "source": "rudy's sliding-joint tree (tests/all/recursive_joints.rs slider_tree!), by SymPy's KanesMethod",
        "kane": kane,
        "doc": {"constants": values, "initial": dict(zip(list(q) + list(u), y0)), "specifieds": {T: 0.3},
                "t_end": 1.0},
        "extra": {},
        "g": g,
    }


def floating_tree():
    """A floating base with a hinged pendulum (rudy's `floating_tree!`): a
    free body (translations q0..q2 along N, body-fixed 'xyz' angles q3..q5,
    speeds the mass center's velocity in N and the angular velocity in the
    body's axes) with a product of inertia, and a pendulum hinged about its
    x axis at h B.z + h/2 B.y from its mass center (q6); gravity -g N.z."""
    g, m, ma, l, h, i1, i2, i3 = sm.symbols('g m ma l h i1 i2 i3')
    q = me.dynamicsymbols('q0:7')
    u = me.dynamicsymbols('u0:7')
    t = me.dynamicsymbols._t
    N = me.ReferenceFrame('N')
    O = me.Point('O')
    O.set_vel(N, 0)
    B = me.ReferenceFrame('B')
    B.orient_body_fixed(N, (q[3], q[4], q[5]), 'xyz')
    B.set_ang_vel(N, u[3] * B.x + u[4] * B.y + u[5] * B.z)
    G = O.locatenew('G', q[0] * N.x + q[1] * N.y + q[2] * N.z)
    G.set_vel(N, u[0] * N.x + u[1] * N.y + u[2] * N.z)
    A = B.orientnew('A', 'Axis', (q[6], B.x))
    A.set_ang_vel(B, u[6] * B.x)
    J = G.locatenew('J', h * B.z + h / 2 * B.y)
    J.v2pt_theory(G, N, B)
    E = J.locatenew('E', l / 2 * A.y)
    E.v2pt_theory(J, N, A)
    bodies = [
        me.RigidBody('base', G, B, m, (me.inertia(B, i1, i2, i3, i3 / 4, i1 / 5, 0), G)),
        me.RigidBody('pendulum', E, A, ma, (me.inertia(A, i2, i1, i2), E)),
    ]
    loads = [(G, -m * g * N.z), (E, -ma * g * N.z)]
    kd = ([u[i] - q[i].diff(t) for i in range(3)] + body_fixed_xyz_kinematics(q[3:6], u[3:6])
          + [u[6] - q[6].diff(t)])
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    kane.kanes_equations(bodies, loads)
    values = {g: 9.81, m: 3.0, ma: 0.7, l: 0.9, h: 0.4, i1: 0.2, i2: 0.3, i3: 0.4}
    y0 = [0.0, 0.0, 1.0, 0.1, 0.2, 0.3, 0.4, 0.5, -0.2, 0.3, 0.7, -0.4, 0.2, 1.1]
    return {
        "model": "floating_tree",
        "source": "rudy's floating-base tree (tests/all/recursive_joints.rs floating_tree!), by SymPy's KanesMethod",
        "kane": kane,
        "doc": {"constants": values, "initial": dict(zip(list(q) + list(u), y0)), "specifieds": {}, "t_end": 1.0},
        "extra": {},
        "g": g,
    }


def pydy_model_options(name, system, constants, x0, t_end):
    """A `pydy.models` system built with its options on, as a reference
    spec: KanesMethod from the System, odeint from x0."""
    kane = system.eom_method
    syms = sorted(system.constants_symbols, key=str)
    specifieds = sorted(system.specifieds_symbols, key=str)
    g = next((c for c in syms if str(c) == "g"), None)
    return {
        "model": name,
        "source": "pydy.models (PyDy 0.9.4) with its options on",
        "kane": kane,
        "doc": {"constants": dict(zip(syms, constants)), "initial": dict(zip(list(kane.q) + list(kane.u), x0)),
                "specifieds": {s: 0.3 * (k + 1) for k, s in enumerate(specifieds)}, "t_end": t_end},
        "extra": {},
        "g": g,
    }


def pend2_options():
    """`n_link_pendulum_on_cart(2, cart_force=True, joint_torques=True)`."""
    from pydy.models import n_link_pendulum_on_cart
    sys_ = n_link_pendulum_on_cart(2, cart_force=True, joint_torques=True)
    return pydy_model_options("pend2_options", sys_, [9.81, 0.5, 0.8, 1.0, 0.7, 0.4],
                              [0.1, 1.2, 1.0, 0.0, 0.3, -0.2], 2.0)


def mmsd2_options():
    """`multi_mass_spring_damper(2, apply_gravity=True, apply_external_forces=True)`."""
    from pydy.models import multi_mass_spring_damper
    sys_ = multi_mass_spring_damper(2, apply_gravity=True, apply_external_forces=True)
    return pydy_model_options("mmsd2_options", sys_, [0.3, 0.2, 9.81, 10.0, 8.0, 1.0, 1.5],
                              [0.1, -0.2, 0.0, 0.5], 3.0)


def chaos_scene():
    """The seed's chaos pendulum scene (1.13.11): PyDy's 4x4 transforms of
    its two visualization frames at a few states, as
    `VisualizationFrame.evaluate_transformation_matrix` flattens them."""
    from pydy.viz.shapes import Cylinder, Plane
    from pydy.viz.visualization_frame import VisualizationFrame
    mA, mB, lB, w, h, g = sm.symbols('mA mB lB w h g')
    theta, phi, omega, alpha = me.dynamicsymbols('theta phi omega alpha')
    N = me.ReferenceFrame('N')
    A = N.orientnew('A', 'Axis', (theta, N.y))
    B = A.orientnew('B', 'Axis', (phi, A.z))
    lA = (lB - h / 2) / 2
    No = me.Point('No')
    Ao = No.locatenew('Ao', lA * A.z)
    Bo = No.locatenew('Bo', lB * A.z)
    rod = Cylinder(2 * lA, 0.005, color='red', name='rod')
    plate = Plane(w, h, color='blue', name='plate')
    frames = [
        VisualizationFrame('rod', A.orientnew('rod', 'Axis', (sm.pi / 2, A.x)), Ao, rod),
        VisualizationFrame('plate', B.orientnew('plate', 'Body', (sm.pi / 2, sm.pi / 2, 0), 'XZX'), Bo, plate),
    ]
    states = [theta, phi, omega, alpha]
    constants = [mA, mB, lB, w, h, g]
    values = [0.01, 0.1, 0.2, 0.2, 0.1, 9.81]
    samples = [[0.0, 0.0, 0.0, 0.0], [0.7, -0.4, 0.3, 0.1], [-1.3, 2.1, 0.0, 0.0]]
    out = []
    for x in samples:
        entry = {"state": vec2s(x), "transforms": {}}
        for f in frames:
            f.generate_transformation_matrix(N, No)
            f.generate_numeric_transform_function(states, constants)
            entry["transforms"][f.name] = vec2s(f.evaluate_transformation_matrix(x, values)[0])
        out.append(entry)
    return {
        "model": "chaos_scene",
        "source": "PyDy documentation 1.13.11 (chaos pendulum visualization)",
        "versions": versions(),
        "states": [str(s) for s in states],
        "constants": dict(zip([str(c) for c in constants], vec2s(values))),
        "layout": "VisualizationFrame.evaluate_transformation_matrix: 16 values per frame, the 4x4 with the "
                  "frame's DCM relative to N in the upper left and the position in the last row, flattened",
        "samples": out,
    }


def chaos_model():
    """The seed's chaos pendulum (1.13) as the seed writes it: its symbols,
    frames, points, bodies and KanesMethod (equations formed)."""
    mA, mB, lB, w, h, g = sm.symbols('mA mB lB w h g')
    theta, phi, omega, alpha = me.dynamicsymbols('theta phi omega alpha')
    N, A, B = me.ReferenceFrame('N'), me.ReferenceFrame('A'), me.ReferenceFrame('B')
    A.orient(N, 'Axis', (theta, N.y))
    B.orient(A, 'Axis', (phi, A.z))
    No, Ao, Bo = me.Point('No'), me.Point('Ao'), me.Point('Bo')
    lA = (lB - h / 2) / 2
    Ao.set_pos(No, lA * A.z)
    Bo.set_pos(No, lB * A.z)
    A.set_ang_vel(N, omega * N.y)
    B.set_ang_vel(A, alpha * A.z)
    No.set_vel(N, 0)
    Ao.v2pt_theory(No, N, A)
    Bo.v2pt_theory(No, N, A)
    IAxx = sm.S(1) / 12 * mA * (2 * lA)**2
    IA = (me.inertia(A, IAxx, IAxx, 0), Ao)
    IB = (me.inertia(B, sm.S(1) / 12 * mB * h**2, sm.S(1) / 12 * mB * (w**2 + h**2), sm.S(1) / 12 * mB * w**2), Bo)
    rod = me.RigidBody('rod', Ao, A, mA, IA)
    plate = me.RigidBody('plate', Bo, B, mB, IB)
    loads = [(Ao, mA * g * N.z), (Bo, mB * g * N.z)]
    kin_diff = (omega - theta.diff(), alpha - phi.diff())
    kane = me.KanesMethod(N, q_ind=(theta, phi), u_ind=(omega, alpha), kd_eqs=kin_diff)
    kane.kanes_equations((rod, plate), loads=loads)
    symbols = [theta, phi, omega, alpha, mA, mB, lB, w, h, g]
    return symbols, N, A, B, No, Ao, Bo, rod, plate, kane


def chaos_symbolic():
    """The chaos pendulum's symbolic intermediate results at seeded random
    points: the velocities of the mass centers and the plate's angular
    velocity in N, their partial velocities with respect to omega and alpha
    (components in N), the kinetic energy, and KanesMethod's mass matrix and
    forcing."""
    symbols, N, A, B, No, Ao, Bo, rod, plate, kane = chaos_model()
    theta, phi, omega, alpha = symbols[:4]
    names = ["theta", "phi", "omega", "alpha", "mA", "mB", "lB", "w", "h", "g"]
    quantities = {
        "v_Ao_N": Ao.vel(N), "v_Bo_N": Bo.vel(N), "w_B_N": B.ang_vel_in(N),
        "v_Ao_N_omega": Ao.vel(N).diff(omega, N), "v_Ao_N_alpha": Ao.vel(N).diff(alpha, N),
        "v_Bo_N_omega": Bo.vel(N).diff(omega, N), "v_Bo_N_alpha": Bo.vel(N).diff(alpha, N),
        "w_B_N_omega": B.ang_vel_in(N).diff(omega, N), "w_B_N_alpha": B.ang_vel_in(N).diff(alpha, N),
    }
    rng = np.random.default_rng(113)
    rates = np.random.default_rng(114)
    samples = []
    for _ in range(5):
        x = list(rng.uniform(-2, 2, 4)) + list(rng.uniform(0.2, 2.0, 6))
        subs = dict(zip(symbols, x))
        entry = {"values": dict(zip(names, vec2s(x)))}
        for key, v in quantities.items():
            entry[key] = vec2s(sympy_num(v.to_matrix(N).subs(subs)))
        entry["kinetic_energy"] = f2s(sm.N((rod.kinetic_energy(N) + plate.kinetic_energy(N)).subs(subs)))
        # Momenta, the plate's energy and an acceleration, with omega' and
        # alpha' from their own generator (the values above stay as they
        # were when these were added).
        wd = list(rates.uniform(-2, 2, 2))
        entry["omega_dot"], entry["alpha_dot"] = vec2s(wd)
        with_rates = dict(subs)
        with_rates.update({omega.diff(): wd[0], alpha.diff(): wd[1]})
        entry["L_rod_N"] = vec2s(sympy_num(rod.linear_momentum(N).to_matrix(N).subs(subs)))
        entry["H_plate_No_N"] = vec2s(sympy_num(plate.angular_momentum(No, N).to_matrix(N).subs(subs)))
        entry["kinetic_energy_plate"] = f2s(sm.N(plate.kinetic_energy(N).subs(subs)))
        entry["a_Bo_N"] = vec2s(sympy_num(Bo.a2pt_theory(No, N, A).to_matrix(N).subs(with_rates)))
        entry["mass_matrix"] = mat2s(sympy_num(kane.mass_matrix.subs(subs)))
        entry["forcing"] = vec2s(sympy_num(kane.forcing.subs(subs)))
        samples.append(entry)
    return {
        "model": "chaos_symbolic",
        "source": "PyDy documentation 1.13 (chaos pendulum), SymPy's intermediate results",
        "versions": versions(),
        "layout": "vectors as components in N; mass_matrix and forcing of KanesMethod (M u' = f, u = [omega, alpha])",
        "samples": samples,
    }


def chaos_printed():
    """rudy's SymPy source for the chaos pendulum's mass matrix and forcing
    (`chaos_printed.json`, written by `RUDY_WRITE_PRINTED=1 cargo test -p
    dyn-symbolic --test sympy_chaos`), read back with `sympify` and compared
    with KanesMethod's own entries: `equal` when `simplify` of the
    difference is 0 (and, as a second opinion, it vanishes at five random
    points to 1e-12)."""
    symbols, N, A, B, No, Ao, Bo, rod, plate, kane = chaos_model()
    here = os.path.dirname(os.path.abspath(__file__))
    ours = json.load(open(os.path.join(here, "chaos_printed.json")))
    theirs = {"mass_matrix": list(kane.mass_matrix), "forcing": list(kane.forcing)}
    t = sm.Symbol('t')
    names = {str(s.func) if s.args else str(s): s.func if s.args else s for s in symbols}
    rng = np.random.default_rng(7)
    out = {"source": "rudy's dyn-symbolic printer (Mechanics::to_sympy), checked by SymPy", "versions": versions()}
    for key, entries in ours.items():
        checked = []
        for text, want in zip(entries, theirs[key]):
            got = sm.sympify(text, locals=dict(names, t=t))
            diff = sm.simplify(got - want)
            points = [dict(zip(symbols, rng.uniform(0.2, 2.0, len(symbols)))) for _ in range(5)]
            numeric = all(abs(float(sm.N((got - want).subs(p)))) < 1e-12 for p in points)
            checked.append({"text": text, "equal": bool(diff == 0 and numeric)})
        out[key] = checked
    return out


# ---------------------------------------------------------------------------
# Part b/c) points, rhs cross checks and trajectory for one model
# ---------------------------------------------------------------------------

def rel_diff(a, b):
    """max |a - b| / max(1, |a|), as in the shared references."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b) / np.maximum(1.0, np.abs(a))))


def model_reference(spec):
    kane = spec["kane"]
    q = list(kane.q)
    u = list(kane.u)
    states = q + u
    mm_full = kane.mass_matrix_full
    f_full = kane.forcing_full

    # Ordering: states as KanesMethod/System has them (q then u); constants
    # and specifieds sorted by their printed name.
    syst = System(kane)
    assert list(syst.states) == states
    constants = sorted(syst.constants_symbols, key=str)
    specifieds = sorted(syst.specifieds_symbols, key=str)
    t = me.dynamicsymbols._t

    # Direct evaluation: SymPy lambdify (cse=True) of the full matrices.
    args = states + specifieds + constants
    eval_mm = sm.lambdify(args, mm_full, modules="numpy", cse=True)
    eval_f = sm.lambdify(args, f_full, modules="numpy", cse=True)

    def full_mats(x, r, p):
        a = list(x) + list(r) + list(p)
        return (np.asarray(eval_mm(*a), float),
                np.asarray(eval_f(*a), float).ravel())

    def rhs_solve(x, _t, r, p):
        mm, ff = full_mats(x, r, p)
        return np.linalg.solve(mm, ff)

    # PyDy's generated rhs: once from the full matrices (as in the conical
    # pendulum doc), once in PyDy's minimal form (M u' = F, q' = G).
    extra = {"specifieds": specifieds} if specifieds else {}
    rhs_pydy_full = generate_ode_function(
        f_full, q, u, constants, mass_matrix=mm_full,
        generator='lambdify', **extra)
    kdd = kane.kindiffdict()
    rhs_pydy_min = generate_ode_function(
        kane.forcing, q, u, constants, mass_matrix=kane.mass_matrix,
        coordinate_derivatives=sm.Matrix([kdd[qi.diff(t)] for qi in q]),
        generator='lambdify', **extra)

    def call(fun, x, tt, r, p):
        return fun(x, tt, r, p) if specifieds else fun(x, tt, p)

    # Seeded sample points.  Per point, in this order: q, u ~ U(-1.5, 1.5)
    # (len(q) then len(u) draws), constants ~ U(0.5, 2) in sorted-name order
    # with g then overwritten by 9.81, specifieds ~ U(-1, 1).
    rng = np.random.default_rng(SEED)
    points = []
    worst = {"pydy_full": 0.0, "pydy_min": 0.0}
    for _ in range(N_POINTS):
        xq = rng.uniform(-1.5, 1.5, len(q))
        xu = rng.uniform(-1.5, 1.5, len(u))
        x = np.hstack((xq, xu))
        p = rng.uniform(0.5, 2.0, len(constants))
        if spec["g"] is not None:
            p[constants.index(spec["g"])] = 9.81
        r = rng.uniform(-1.0, 1.0, len(specifieds))
        mm, ff = full_mats(x, r, p)
        rhs = np.linalg.solve(mm, ff)
        worst["pydy_full"] = max(worst["pydy_full"],
                                 rel_diff(rhs, call(rhs_pydy_full, x, 0.0, r, p)))
        worst["pydy_min"] = max(worst["pydy_min"],
                                rel_diff(rhs, call(rhs_pydy_min, x, 0.0, r, p)))
        points.append({
            "state": vec2s(x), "constants": vec2s(p), "specifieds": vec2s(r),
            "rhs": vec2s(rhs), "mass_matrix_full": mat2s(mm),
            "forcing_full": vec2s(ff),
        })

    def trajectory(run):
        """odeint at 1e-12 from run's constants, specifieds and initial state,
        with error estimates: the direct-solve rhs at the same tolerance,
        odeint at 1e-10, and DOP853 at 1e-13."""
        p_run = np.array([run["constants"][c] for c in constants], float)
        r_run = np.array([run["specifieds"][s] for s in specifieds], float)
        x0 = np.array([run["initial"][s] for s in states], float)
        times = np.linspace(0.0, run["t_end"], 11)
        ode_args = (r_run, p_run) if specifieds else (p_run,)
        tol = dict(rtol=1e-12, atol=1e-12, mxstep=1000000)
        traj = odeint(rhs_pydy_full, x0, times, args=ode_args, **tol)
        traj_solve = odeint(rhs_solve, x0, times, args=(r_run, p_run), **tol)
        traj_loose = odeint(rhs_pydy_full, x0, times, args=ode_args,
                            rtol=1e-10, atol=1e-10, mxstep=1000000)
        dop = solve_ivp(lambda tt, x: rhs_solve(x, tt, r_run, p_run),
                        (0.0, run["t_end"]), x0, method="DOP853",
                        t_eval=times, rtol=1e-13, atol=1e-13)
        assert dop.success, dop.message

        def maxabs(a, b):
            return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))

        out = {"description": run["description"]} if "description" in run else {}
        out.update({
            "integrator": "scipy odeint (LSODA) rtol=atol=1e-12, mxstep=1000000",
            "generator": "pydy generate_ode_function lambdify (full matrices)",
            "constants": vec2s(p_run),
            "specifieds": vec2s(r_run),
            "x0": vec2s(x0),
            "times": vec2s(times),
            "states": mat2s(traj),
            "max_abs_diff_estimates": {
                "vs_solve_full_same_tol": maxabs(traj, traj_solve),
                "vs_odeint_tol_1e-10": maxabs(traj, traj_loose),
                "vs_DOP853_tol_1e-13": maxabs(traj, dop.y.T),
            },
        })
        return out

    data = {
        "model": spec["model"],
        "source": spec["source"],
        "seed": SEED,
        "generator": ("sympy lambdify cse=True (mass_matrix_full, forcing_full, "
                      "rhs = numpy.linalg.solve of them); cross-checked with pydy "
                      "generate_ode_function generator='lambdify'"),
        "versions": versions(),
        "states": [str(s) for s in states],
        "constants": [str(c) for c in constants],
        "specifieds": [str(s) for s in specifieds],
        "rhs_signature": ("rhs(x, t, p) or rhs(x, t, r, p), x = q + u, p and r "
                          "in the orders of 'constants' and 'specifieds'"),
        "rhs_form": ("numpy.linalg.solve(mass_matrix_full, forcing_full) "
                     "(KanesMethod defaults; SymPy 1.14's mass_matrix_full has "
                     "an identity kinematic block)"),
        "sampling": ("numpy default_rng(seed); per point: q ~ U(-1.5, 1.5), "
                     "u ~ U(-1.5, 1.5), constants ~ U(0.5, 2) in the listed "
                     "order" + (" then g = 9.81" if spec["g"] is not None else "")
                     + ", specifieds ~ U(-1, 1)"),
        "max_rel_diff_solve_full_vs": {
            "pydy_lambdify_full": worst["pydy_full"],
            "pydy_lambdify_min_form": worst["pydy_min"],
            "definition": "max |a - b| / max(1, |a|) over all points and entries",
        },
        "points": points,
        "trajectory": trajectory(spec["doc"]),
    }
    for key, run in spec.get("extra_trajectories", {}).items():
        data[key] = trajectory(run)
    data.update(spec["extra"])
    return data


def bicycle_kane():
    """The seed's Carvallo-Whipple bicycle (1.12), as the seed writes it."""
    N, A, B, C, D, E, F = [me.ReferenceFrame(n) for n in "NABCDEF"]
    q3, q4, q5, q7 = me.dynamicsymbols("q3 q4 q5 q7")
    u3, u4, u5, u6, u7, u8 = me.dynamicsymbols("u3 u4 u5 u6 u7 u8")
    A.orient(N, "Axis", (q3, N.z))
    B.orient(A, "Axis", (q4, A.x))
    C.orient(B, "Axis", (q5, B.y))
    E.orient(C, "Axis", (q7, C.z))
    rf, rr = sm.symbols("rf rr")
    d1, d2, d3 = sm.symbols("d1 d2 d3")
    l1, l2, l3, l4 = sm.symbols("l1 l2 l3 l4")
    g = sm.symbols("g")
    mc, md, me_, mf = sm.symbols("mc md me mf")
    ic11, ic22, ic33, ic31 = sm.symbols("ic11 ic22 ic33 ic31")
    id11, id22 = sm.symbols("id11 id22")
    ie11, ie22, ie33, ie31 = sm.symbols("ie11 ie22 ie33 ie31")
    if11, if22 = sm.symbols("if11 if22")
    T4, T6, T7 = me.dynamicsymbols("T4 T6 T7")
    dn = me.Point("dn")
    do = me.Point("do")
    do.set_pos(dn, -rr * B.z)
    co = me.Point("co")
    co.set_pos(do, l1 * C.x + l2 * C.z)
    ce = me.Point("ce")
    ce.set_pos(do, d1 * C.x)
    fo = me.Point("fo")
    fo.set_pos(ce, d2 * E.z + d3 * E.x)
    eo = me.Point("eo")
    eo.set_pos(fo, l3 * E.x + l4 * E.z)
    fn = me.Point("fn")
    fn.set_pos(fo, rf * E.y.cross(A.z).cross(E.y).normalize())
    holonomic = fn.pos_from(dn).dot(A.z)
    t = me.dynamicsymbols._t
    kinematical = [q3.diff(t) - u3, q4.diff(t) - u4, q5.diff(t) - u5, q7.diff(t) - u7]
    A.set_ang_vel(N, u3 * N.z)
    B.set_ang_vel(A, u4 * A.x)
    C.set_ang_vel(B, u5 * B.y)
    D.set_ang_vel(C, u6 * C.y)
    E.set_ang_vel(C, u7 * C.z)
    F.set_ang_vel(E, u8 * E.y)
    dn.set_vel(N, 0.0 * N.x)
    do.v2pt_theory(dn, N, D)
    co.v2pt_theory(do, N, C)
    ce.v2pt_theory(do, N, C)
    fo.v2pt_theory(ce, N, E)
    eo.v2pt_theory(fo, N, E)
    fn.v2pt_theory(fo, N, F)
    nonholonomic = [fn.vel(N).dot(A.x), fn.vel(N).dot(A.z), fn.vel(N).dot(A.y)]
    Ic = me.inertia(C, ic11, ic22, ic33, 0.0, 0.0, ic31)
    Id = me.inertia(C, id11, id22, id11, 0.0, 0.0, 0.0)
    Ie = me.inertia(E, ie11, ie22, ie33, 0.0, 0.0, ie31)
    If = me.inertia(E, if11, if22, if11, 0.0, 0.0, 0.0)
    bodies = [
        me.RigidBody("Rear Frame", co, C, mc, (Ic, co)),
        me.RigidBody("Rear Wheel", do, D, md, (Id, do)),
        me.RigidBody("Front Frame", eo, E, me_, (Ie, eo)),
        me.RigidBody("Front Wheel", fo, F, mf, (If, fo)),
    ]
    loads = [
        (co, mc * g * A.z), (do, md * g * A.z), (eo, me_ * g * A.z), (fo, mf * g * A.z),
        (C, T4 * A.x - T6 * B.y - T7 * C.z), (D, T6 * C.y), (E, T7 * C.z),
    ]
    kane = me.KanesMethod(N, [q3, q4, q7], [u4, u6, u7], kd_eqs=kinematical, q_dependent=[q5],
                          configuration_constraints=[holonomic], u_dependent=[u3, u5, u8],
                          velocity_constraints=nonholonomic)
    fr, frstar = kane.kanes_equations(bodies, loads)
    return kane, fr, frstar


def bicycle_fr():
    """SymPy's fr and frstar of the seed's bicycle (three independent speeds,
    frstar in terms of all six speed rates) at the five points of
    pydy/bicycle.json, with the speed rates from their own seeded generator."""
    kane, fr, frstar = bicycle_kane()
    pydy = json.load(open(os.path.join(HERE, "pydy", "bicycle.json")))
    states = list(kane.q) + list(kane.u)
    free = sorted(set().union(*[e.free_symbols for e in list(fr) + list(frstar)]) - {me.dynamicsymbols._t},
                  key=lambda s: s.name)
    constants = [sm.Symbol(n) for n in pydy["constants"]]
    specifieds = list(me.dynamicsymbols("T4 T6 T7"))
    rates = [u.diff() for u in kane.u]
    args = rates + states + constants + specifieds
    f = sm.lambdify(args, [fr, frstar], cse=True)
    rng = np.random.default_rng(115)
    points = []
    for p in pydy["points"]:
        ud = list(rng.uniform(-2, 2, len(rates)))
        values = ud + [float(v) for v in p["state"]] + [float(v) for v in p["constants"]] \
            + [float(v) for v in p["specifieds"]]
        fr_v, frstar_v = f(*values)
        points.append({"speed_rates": vec2s(ud), "fr": vec2s(np.asarray(fr_v, dtype=float).ravel()),
                       "frstar": vec2s(np.asarray(frstar_v, dtype=float).ravel())})
    return {
        "model": "bicycle_fr",
        "source": "PyDy documentation 1.12 (Carvallo-Whipple bicycle), SymPy's KanesMethod fr and frstar",
        "versions": versions(),
        "layout": "points of pydy/bicycle.json in order (states, constants, specifieds there); speed_rates in the "
                  "order of kane.u (u4, u6, u7, u3, u5, u8); fr, frstar one per independent speed (u4, u6, u7)",
        "free_symbols": [str(s) for s in free],
        "points": points,
    }


def rocket_car_model():
    """The seed's rocket car (1.18): frames, points, the rolling constraints
    solved with linsolve, as the seed writes them."""
    N = me.ReferenceFrame("N")
    q1, q2, q3, q4, q5, q6, q7, q8 = me.dynamicsymbols("q1:9")
    A2 = N.orientnew("A_2", "Axis", [q3, N.z])
    A1 = A2.orientnew("A_1", "Axis", [q4, A2.z])
    B1 = A1.orientnew("B_1", "Axis", [q5, A1.y])
    B2 = A1.orientnew("B_2", "Axis", [q6, A1.y])
    B3 = A2.orientnew("B_3", "Axis", [q7, A2.y])
    B4 = A2.orientnew("B_4", "Axis", [q8, A2.y])
    t = me.dynamicsymbols._t
    O = me.Point("O")
    O.set_vel(N, 0)
    L, l, a, b, r1, r2 = sm.symbols("L, l, a, b, r_1, r_2")
    Q = O.locatenew("Q", q1 * N.x + q2 * N.y)
    P = Q.locatenew("P", L * -A2.x)
    C = P.locatenew("C", l * A2.x)
    Q.set_vel(N, Q.pos_from(O).dt(N))
    P.v2pt_theory(Q, N, A2)
    C.v2pt_theory(P, N, A2)
    u1, u2 = me.dynamicsymbols("u_1:3")
    z1 = sm.Eq(u1, A1.ang_vel_in(A2).dot(A1.z))
    z2 = sm.Eq(u2, Q.vel(N).dot(A1.x))
    u = sm.trigsimp(sm.solve([z1, z2], A1.ang_vel_in(A2).dot(A1.z), Q.vel(N).dot(A1.x)))
    cons = []
    for center_of, frame, wheel, offset, radius in [
        (Q, A1, B1, a * A1.y, r1), (Q, A1, B2, -a * A1.y, r1), (P, A2, B3, b * A2.y, r2), (P, A2, B4, -b * A2.y, r2),
    ]:
        center = center_of.locatenew("center", offset)
        center.v2pt_theory(center_of, N, frame)
        ground = center.locatenew("ground", radius * -frame.z)
        ground.v2pt_theory(center, N, wheel)
        cons.append([me.dot(ground.vel(N).simplify(), uv).simplify().subs(u) for uv in frame])
    eqs = [cons[0][0], cons[0][1], cons[1][0], cons[2][0], cons[2][1], cons[3][0],
           A1.ang_vel_in(A2).dot(A1.z) - u1, Q.vel(N).dot(A1.x) - u2]
    qd = [qi.diff(t) for qi in (q1, q2, q3, q4, q5, q6, q7, q8)]
    solution = sm.linsolve(eqs, qd)
    soldict = dict(zip(qd, [sm.simplify(v) for v in list(solution.args[0])]))
    return dict(N=N, A1=A1, A2=A2, B=[B1, B2, B3, B4], Q=Q, P=P, C=C, q=[q1, q2, q3, q4, q5, q6, q7, q8],
                u=[u1, u2], consts=dict(L=L, l=l, a=a, b=b, r1=r1, r2=r2), soldict=soldict, t=t)


def rocket_car():
    """The rocket car's extended Kane's equations two ways, which must agree:
    (1) the seed's steps (1.18.4-1.18.14) with the gyrostats' internal
    inertia forces reconstructed from Kane & Levinson's formula (the seed's
    code for them does not parse), and (2) SymPy's KanesMethod with each
    wheel a massless rigid body of axial inertia J, the rocket a particle of
    mass m(t) and the thrust a force m'(t) C(t) (-A2.x) at P. At seeded
    points: q', the mass matrix and forcing of M u' = f, and u'."""
    c = rocket_car_model()
    N, A1, A2, Q, P, C, t = c["N"], c["A1"], c["A2"], c["Q"], c["P"], c["C"], c["t"]
    B1, B2, B3, B4 = c["B"]
    q1, q2, q3, q4, q5, q6, q7, q8 = c["q"]
    u1, u2 = c["u"]
    soldict = c["soldict"]
    L, l, a, b, r1, r2 = [c["consts"][k] for k in ("L", "l", "a", "b", "r1", "r2")]
    M1, M2 = sm.symbols("M_1, M_2")
    m = me.dynamicsymbols("m")
    Cth = me.dynamicsymbols("C")
    I1x, I1y, I1z = sm.symbols("I_{1_x}, I_{1_y}, I_{1_z}")
    I2x, I2y, I2z = sm.symbols("I_{2_x}, I_{2_y}, I_{2_z}")
    J1, J2 = sm.symbols("J_1, J_2")
    I1 = me.inertia(A1, I1x, I1y, I1z)
    I2 = me.inertia(A2, I2x, I2y, I2z)
    ud = [u1.diff(t), u2.diff(t)]

    # (1) The seed's steps.
    N_v_Q = Q.vel(N).subs(soldict).express(A1).simplify()
    N_v_P = P.vel(N).subs(soldict).express(A2).simplify()
    N_v_C = C.vel(N).subs(soldict).express(A2).simplify()
    N_w_A1 = A1.ang_vel_in(N).subs(soldict).express(A1).simplify()
    N_w_A2 = A2.ang_vel_in(N).subs(soldict).express(A2).simplify()
    V_Q = [N_v_Q.diff(ui, N) for ui in (u1, u2)]
    V_P = [N_v_P.diff(ui, N) for ui in (u1, u2)]
    V_C = [N_v_C.diff(ui, N) for ui in (u1, u2)]
    w_A1 = [N_w_A1.diff(ui, N) for ui in (u1, u2)]
    w_A2 = [N_w_A2.diff(ui, N) for ui in (u1, u2)]
    N_a_P = N_v_P.dt(N).subs(soldict)
    N_a_C = N_v_C.dt(N).subs(soldict)
    N_a_Q = N_v_Q.dt(N).subs(soldict)
    N_aa_A1 = N_w_A1.dt(N).subs(soldict)
    N_aa_A2 = N_w_A2.dt(N).subs(soldict)
    Fstar_G1, Tstar_G1 = -M1 * N_a_Q, -(N_aa_A1.dot(I1) + me.cross(N_w_A1, I1.dot(N_w_A1)))
    Fstar_G2, Tstar_G2 = -M2 * N_a_C, -(N_aa_A2.dot(I2) + me.cross(N_w_A2, I2.dot(N_w_A2)))
    Fstar_P = -m * N_a_P

    def gyrostat_internal(J, w, frame, rotor_rates, r):
        """Kane & Levinson: -J {w_r . [q_k'' g1 + q_k' (w3 g2 - w2 g3)] +
        C_kr (w1' + q_k'')} for each rotor k of axis g1 = frame.y, with
        (g1, g2, g3) = (y, z, x) and w_i = w . g_i."""
        g1, g2, g3 = frame.y, frame.z, frame.x
        w1, w2, w3 = w.dot(g1), w.dot(g2), w.dot(g3)
        total = 0
        for qk in rotor_rates:
            qkd = soldict[qk.diff(t)]
            qkdd = qkd.diff(t).subs(soldict)
            Ckr = qkd.diff(c["u"][r])
            total += -J * (w_A_r(frame, r).dot(qkdd * g1 + qkd * (w3 * g2 - w2 * g3))
                           + Ckr * ((w1.diff(t)).subs(soldict) + qkdd))
        return total

    def w_A_r(frame, r):
        return (w_A1 if frame is A1 else w_A2)[r]

    fstar = []
    for r in range(2):
        G1 = V_Q[r].dot(Fstar_G1) + w_A1[r].dot(Tstar_G1) + gyrostat_internal(J1, N_w_A1, A1, [q5, q6], r)
        G2 = V_C[r].dot(Fstar_G2) + w_A2[r].dot(Tstar_G2) + gyrostat_internal(J2, N_w_A2, A2, [q7, q8], r)
        Pr = V_P[r].dot(Fstar_P)
        fstar.append(G1 + G2 + Pr)
    fprime = [V_P[r].dot(-Cth * A2.x) * m.diff(t) for r in range(2)]
    kane_seed = [sm.expand((fstar[r] + fprime[r]).subs(soldict)) for r in range(2)]

    # (2) KanesMethod: wheels as massless rigid bodies of axial inertia J.
    bodies = [me.RigidBody("G1", Q, A1, M1, (I1, Q)), me.RigidBody("G2", C, A2, M2, (I2, C)),
              me.Particle("Pm", P, m)]
    for wheel, J, center_of, frame, offset in [(B1, J1, Q, A1, a * A1.y), (B2, J1, Q, A1, -a * A1.y),
                                             (B3, J2, P, A2, b * A2.y), (B4, J2, P, A2, -b * A2.y)]:
        center = center_of.locatenew("wheel", offset)
        center.v2pt_theory(center_of, N, frame)
        bodies.append(me.RigidBody(wheel.name, center, wheel, 0, (me.inertia(frame, 0, J, 0), center)))
    kd = [qdk - v for qdk, v in soldict.items()]
    kane = me.KanesMethod(N, c["q"], [u1, u2], kd_eqs=kd)
    # SymPy's KanesMethod takes a particle's inertia force as -d(m v)/dt =
    # -m a - m' v; the extended Kane's equations take -m a and the thrust of
    # the material leaving at C relative to the body: the load m' (C + v_P)
    # gives exactly them.
    loads = [(P, m.diff(t) * (-Cth * A2.x + P.vel(N)))]
    kane.kanes_equations(bodies, loads)
    MM, FF = kane.mass_matrix, kane.forcing

    # The seed's kane_1_eq closed form (1.18.14).
    kane_1_seed_eq = -(I1z * r1**2 + 2 * J1 * a**2) * (L * ud[0] + u1 * u2 * sm.cos(q4) + sm.sin(q4) * ud[1]) / (L * r1**2)

    names = ["q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8", "u1", "u2"]
    constant_syms = [L, l, a, b, r1, r2, M1, M2, I1x, I1y, I1z, I2x, I2y, I2z, J1, J2]
    constant_names = ["L", "l", "a", "b", "r1", "r2", "M1", "M2", "I1x", "I1y", "I1z", "I2x", "I2y", "I2z", "J1", "J2"]
    md, md_sym = m.diff(t), sm.Symbol("m_dt")
    rng = np.random.default_rng(116)
    samples, worst_two_ways, worst_closed_form = [], 0.0, 0.0
    for _ in range(5):
        state = list(rng.uniform(-1.5, 1.5, 8)) + list(rng.uniform(-2, 2, 2))
        consts = list(rng.uniform(0.3, 2.0, len(constant_syms)))
        mv, mdv, Cv = float(rng.uniform(0.5, 2.0)), float(rng.uniform(-1.0, -0.1)), float(rng.uniform(0.5, 3.0))
        subs = dict(zip(c["q"] + [u1, u2], state))
        subs.update(zip(constant_syms, consts))
        subs.update({m: mv, Cth: Cv})
        mm_num = np.array(sm.N(MM.subs(md, mdv).subs(subs)), dtype=float)
        ff_num = np.array(sm.N(FF.subs(md, mdv).subs(subs)), dtype=float).ravel()
        ff_zero = np.array(sm.N(FF.subs(md, 0).subs(subs)), dtype=float).ravel()
        udot = np.linalg.solve(mm_num, ff_num)
        # The seed's steps give the same equations: residual at u'.
        rates = dict(zip(ud, udot))
        for r in range(2):
            res = float(sm.N(kane_seed[r].subs(md, mdv).subs(rates).subs(subs)))
            worst_two_ways = max(worst_two_ways, abs(res))
        res1 = float(sm.N(kane_1_seed_eq.subs(rates).subs(subs)))
        worst_closed_form = max(worst_closed_form, abs(res1))
        qdot = [float(sm.N(soldict[qk.diff(t)].subs(subs))) for qk in c["q"]]
        samples.append({
            "state": dict(zip(names, vec2s(state))),
            "constants": dict(zip(constant_names, vec2s(consts))),
            "m": f2s(mv), "m_dt": f2s(mdv), "C": f2s(Cv),
            "qdot": vec2s(qdot), "mass_matrix": mat2s(mm_num), "forcing": vec2s(ff_num), "udot": vec2s(udot),
            "udot_without_thrust": vec2s(np.linalg.solve(mm_num, ff_zero)),
        })
    if worst_two_ways > 1e-9 or worst_closed_form > 1e-9:
        raise SystemExit(f"the formulations disagree: {worst_two_ways}, {worst_closed_form}")
    return {
        "model": "rocket_car",
        "source": "PyDy documentation 1.18 (rocket car, Ge 1982), SymPy: the seed's steps with the gyrostat terms "
                  "reconstructed, and KanesMethod with massless rigid rotors; the two agree",
        "versions": versions(),
        "layout": "speeds u1 = q4', u2 = v_Q . A1.x; mass matrix and forcing of M [u1', u2'] = f (KanesMethod); "
                  "qdot the linsolve solution; m_dt = m'(t), C the ejection speed; udot_without_thrust with m' = 0 "
                  "(ordinary Kane's equations of a particle of mass m)",
        "agreement": {"seed_steps_vs_kanes_method": worst_two_ways, "seed_kane_1_eq": worst_closed_form},
        "samples": samples,
    }


def main():
    only = sys.argv[1:]
    if not only:
        write_json("sympy_dcm.json", make_dcm_reference())
    if not only or "chaos_scene" in only:
        write_json("chaos_scene.json", chaos_scene())
    if not only or "chaos_symbolic" in only:
        write_json("chaos_symbolic.json", chaos_symbolic())
    if not only or "rocket_car" in only:
        write_json("rocket_car.json", rocket_car())
    if not only or "bicycle_fr" in only:
        write_json("bicycle_fr.json", bicycle_fr())
    if not only or "chaos_printed" in only:
        write_json("chaos_printed_checked.json", chaos_printed())
    for build in (astrobee, conical3, nbody2, nbody_seed3, pend2_options, mmsd2_options, slider_tree,
                  floating_tree):
        if only and build.__name__ not in only:
            continue
        spec = build()
        write_json(spec["model"] + ".json", model_reference(spec))


if __name__ == "__main__":
    main()
