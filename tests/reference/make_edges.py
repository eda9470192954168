"""Reference values for the edges of issue 31, computed with SymPy 1.14's own
mechanics classes, the models written as SymPy's test suite writes them:

* ``kane5_disc``: sympy/physics/mechanics/tests/test_kane5.py's rolling disc
  (implicit kinematic equations, the contact point's speeds u4, u5 dependent
  through the two no-slip constraints, the mass center's velocity free of
  them), as ``test_kane_rolling_disc_lu`` forms it; per state the
  independent states, the dependent speeds from ``kane._Ars`` and x' from
  ``mass_matrix_full`` and ``forcing_full`` (LU), at the test's two states
  and at seeded ones.
* ``two_methods``: a double pendulum's frames, points and particles, and on
  them two KanesMethods formed one after the other (u = q' first, then
  q1' = 2 w1, q2' = w1 + w2) and a LagrangesMethod: each one's mass matrix
  and forcing, and the points' velocities in N after all three, at seeded
  states (forming one method leaves the frames and points to the next).
* ``test_aux``: test_kane.py's ``test_aux`` rolling disc, its two
  KanesMethods over the same frames and points (auxiliary speeds by hand,
  then ``u_auxiliary``): ``fr`` and ``frstar`` of the motion's speeds, with
  the auxiliary speeds and their rates zero, at seeded states and rates
  (without the test's ``a2pt_theory``: see the comment there).
* ``chaos_frstar``: the seed's chaos pendulum (1.13): ``fr`` and ``frstar``
  at seeded states and rates (``frstar`` holds the inertia forces alone).

    python3 make_edges.py > edges.json

Floats are stored as their shortest round-trip text.
"""

import json
import random

import sympy
from sympy import Matrix, symbols
from sympy.physics.mechanics import (KanesMethod, LagrangesMethod, Lagrangian, Particle, Point,
                                     ReferenceFrame, RigidBody, cross, dot, dynamicsymbols, inertia)

DIGITS = 30
rng = random.Random(20261222)
t = dynamicsymbols._t


def num(x):
    return float(sympy.N(x, DIGITS))


def evaluate(expr, values):
    return expr.xreplace(values).evalf(DIGITS)


def with_rates(values, names, rates):
    """`values` with the first derivatives of `names` (replaced first: an
    xreplace of q would touch q')."""
    out = {n.diff(t): sympy.Float(v, DIGITS) for n, v in zip(names, rates)}
    out.update(values)
    return out


def kane5_disc():
    q1, q2, q3, q4, q5, u1, u2, u3, u4, u5 = dynamicsymbols('q1:6 u1:6')
    g, r, m = symbols('g r m')
    ground = RigidBody('ground')
    disc = RigidBody('disk', mass=m)
    disc.inertia = (m * r ** 2 / 4 * inertia(disc.frame, 1, 2, 1), disc.masscenter)
    ground.masscenter.set_vel(ground.frame, 0)
    disc.masscenter.set_vel(disc.frame, 0)
    int_frame = ReferenceFrame('int_frame')
    int_frame.orient_body_fixed(ground.frame, (q1, q2, 0), 'zxy')
    disc.frame.orient_axis(int_frame, int_frame.y, q3)
    g_w_d = disc.frame.ang_vel_in(ground.frame)
    disc.frame.set_ang_vel(ground.frame, u1 * disc.x + u2 * disc.y + u3 * disc.z)
    cp = ground.masscenter.locatenew('contact_point', q4 * ground.x + q5 * ground.y)
    cp.set_vel(ground.frame, u4 * ground.x + u5 * ground.y)
    disc.masscenter.set_pos(cp, r * int_frame.z)
    disc.masscenter.set_vel(ground.frame, cross(disc.frame.ang_vel_in(ground.frame), disc.masscenter.pos_from(cp)))
    kdes = [g_w_d.dot(disc.x) - u1, g_w_d.dot(disc.y) - u2, g_w_d.dot(disc.z) - u3,
            q4.diff(t) - u4, q5.diff(t) - u5]
    v0 = cp.vel(ground.frame) + cross(disc.frame.ang_vel_in(int_frame), cp.pos_from(disc.masscenter))
    fnh = [v0.dot(ground.x), v0.dot(ground.y)]
    loads = [(disc.masscenter, -disc.mass * g * ground.z)]
    kane = KanesMethod(ground.frame, [q1, q2, q3, q4, q5], [u1, u2, u3], kdes, u_dependent=[u4, u5],
                       velocity_constraints=fnh, bodies=[disc], forcelist=loads,
                       explicit_kinematics=False, constraint_solver='LU')
    kane.kanes_equations()
    q, u = [q1, q2, q3, q4, q5], [u1, u2, u3, u4, u5]
    constants = {g: 9.81, r: 0.26, m: 3.43}
    states = [((0.3, 0.1, 1.97, -0.35, 2.27), (-0.2, 1.3, 0.15)),
              ((3.97, -0.28, 8.2, -0.35, 2.27), (-0.25, -2.2, 0.62))]
    for _ in range(3):
        states.append((tuple(rng.uniform(-1.2, 1.2) for _ in range(5)), tuple(rng.uniform(-2, 2) for _ in range(3))))
    rows = []
    for qv, ui in states:
        values = {k: sympy.Float(v, DIGITS) for k, v in constants.items()}
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(q, qv)})
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(u[:3], ui)})
        dep = evaluate(kane._Ars * Matrix(u[:3]), values)
        values.update({u4: dep[0], u5: dep[1]})
        xd = evaluate(kane.mass_matrix_full, values).LUsolve(evaluate(kane.forcing_full, values))
        rows.append({"q": list(qv), "u": list(ui) + [num(dep[0]), num(dep[1])], "xd": [num(v) for v in xd]})
    return {"constants": {str(k): v for k, v in constants.items()}, "states": rows}


def two_methods():
    q1, q2, u1, u2, w1, w2 = dynamicsymbols('q1 q2 u1 u2 w1 w2')
    l, m, g = symbols('l m g')
    N = ReferenceFrame('N')
    A = N.orientnew('A', 'Axis', (q1, N.z))
    B = N.orientnew('B', 'Axis', (q2, N.z))
    O = Point('O')
    O.set_vel(N, 0)
    P = O.locatenew('P', l * A.x)
    Q = P.locatenew('Q', l * B.x)
    P.v2pt_theory(O, N, A)
    Q.v2pt_theory(P, N, B)
    pa, pb = Particle('pa', P, m), Particle('pb', Q, m)
    loads = [(P, -m * g * N.y), (Q, -m * g * N.y)]
    first = KanesMethod(N, [q1, q2], [u1, u2], kd_eqs=[u1 - q1.diff(t), u2 - q2.diff(t)])
    first.kanes_equations([pa, pb], loads)
    second = KanesMethod(N, [q1, q2], [w1, w2], kd_eqs=[q1.diff(t) - 2 * w1, q2.diff(t) - (w1 + w2)])
    second.kanes_equations([pa, pb], loads)
    pa.potential_energy = m * g * dot(P.pos_from(O), N.y)
    pb.potential_energy = m * g * dot(Q.pos_from(O), N.y)
    lagrange = LagrangesMethod(Lagrangian(N, pa, pb), [q1, q2])
    lagrange.form_lagranges_equations()
    constants = {l: 0.8, m: 1.7, g: 9.81}
    rows = []
    for _ in range(4):
        qv = [rng.uniform(-3, 3) for _ in range(2)]
        uv = [rng.uniform(-2, 2) for _ in range(2)]
        wv = [rng.uniform(-2, 2) for _ in range(2)]
        qd = [rng.uniform(-2, 2) for _ in range(2)]
        base = {k: sympy.Float(v, DIGITS) for k, v in constants.items()}
        base.update({a: sympy.Float(b, DIGITS) for a, b in zip([q1, q2], qv)})
        at_u = {**base, u1: sympy.Float(uv[0], DIGITS), u2: sympy.Float(uv[1], DIGITS)}
        at_w = {**base, w1: sympy.Float(wv[0], DIGITS), w2: sympy.Float(wv[1], DIGITS)}
        at_qd = with_rates(base, [q1, q2], qd)
        mat = lambda x, v: [[num(e) for e in evaluate(x, v).row(i)] for i in range(x.rows)]
        vec = lambda x, v: [num(e) for e in evaluate(x, v)]
        rows.append({
            "q": qv, "u": uv, "w": wv, "qd": qd,
            "first_mass_matrix": mat(first.mass_matrix, at_u), "first_forcing": vec(first.forcing, at_u),
            "second_mass_matrix": mat(second.mass_matrix, at_w), "second_forcing": vec(second.forcing, at_w),
            "lagrange_mass_matrix": mat(lagrange.mass_matrix, at_qd), "lagrange_forcing": vec(lagrange.forcing, at_qd),
            "P_vel_N": vec(P.vel(N).to_matrix(N), at_qd), "Q_vel_N": vec(Q.vel(N).to_matrix(N), at_qd),
        })
    return {"constants": {str(k): v for k, v in constants.items()}, "states": rows}


def test_aux():
    q1, q2, q3, u1, u2, u3 = dynamicsymbols('q1 q2 q3 u1 u2 u3')
    u4, u5, f1, f2 = dynamicsymbols('u4, u5, f1, f2')
    u4d, u5d = dynamicsymbols('u4, u5', 1)
    r, m, g = symbols('r m g')
    N = ReferenceFrame('N')
    Y = N.orientnew('Y', 'Axis', [q1, N.z])
    L = Y.orientnew('L', 'Axis', [q2, Y.x])
    R = L.orientnew('R', 'Axis', [q3, L.y])
    w_R_N_qd = R.ang_vel_in(N)
    R.set_ang_vel(N, u1 * L.x + u2 * L.y + u3 * L.z)
    C = Point('C')
    C.set_vel(N, u4 * L.x + u5 * (Y.z ^ L.x))
    Dmc = C.locatenew('Dmc', r * L.z)
    Dmc.v2pt_theory(C, N, R)
    # (test_aux also sets Dmc's acceleration by a2pt_theory(C, N, R), which
    # takes C for a point of R: with C's own acceleration, the contact
    # point's, that is not the derivative of Dmc's velocity, by
    # -q3' r w_R x L.x. Left out, Dmc.acc(N) is that derivative, as in
    # test_kane.py's test_rolling_disc and as rudy derives it.)
    I = inertia(L, m / 4 * r**2, m / 2 * r**2, m / 4 * r**2)
    kd = [dot(R.ang_vel_in(N) - w_R_N_qd, uv) for uv in L]
    ForceList = [(Dmc, - m * g * Y.z), (C, f1 * L.x + f2 * (Y.z ^ L.x))]
    BodyD = RigidBody('BodyD', Dmc, R, m, (I, Dmc))
    KM = KanesMethod(N, q_ind=[q1, q2, q3], u_ind=[u1, u2, u3, u4, u5], kd_eqs=kd)
    (fr, frstar) = KM.kanes_equations([BodyD], ForceList)
    zero = lambda x: x.subs({u4d: 0, u5d: 0}).subs({u4: 0, u5: 0})
    fr, frstar = zero(fr), zero(frstar)
    KM2 = KanesMethod(N, q_ind=[q1, q2, q3], u_ind=[u1, u2, u3], kd_eqs=kd, u_auxiliary=[u4, u5])
    (fr2, frstar2) = KM2.kanes_equations([BodyD], ForceList)
    fr2, frstar2 = zero(fr2), zero(frstar2)
    constants = {r: 0.3, m: 2.0, g: 9.81}
    rows = []
    for _ in range(4):
        qv = [rng.uniform(-1.5, 1.5) for _ in range(3)]
        uv = [rng.uniform(-3, 3) for _ in range(3)]
        ud = [rng.uniform(-3, 3) for _ in range(3)]
        fv = [rng.uniform(-20, 20) for _ in range(2)]
        values = {k: sympy.Float(v, DIGITS) for k, v in constants.items()}
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip([q1, q2, q3, u1, u2, u3, f1, f2], qv + uv + fv)})
        values = with_rates(values, [u1, u2, u3], ud)
        vec = lambda x: [num(e) for e in evaluate(x, values)]
        rows.append({"q": qv, "u": uv, "ud": ud, "f": fv,
                     "fr": vec(fr[:3, :]), "frstar": vec(frstar[:3, :]),
                     "fr_auxiliary": vec(fr2[:3, :]), "frstar_auxiliary": vec(frstar2[:3, :])})
    return {"constants": {str(k): v for k, v in constants.items()}, "states": rows}


def chaos_frstar():
    mA, mB, lB, w, h, g = symbols('mA mB lB w h g')
    theta, phi, omega, alpha = dynamicsymbols('theta phi omega alpha')
    N, A, B = ReferenceFrame('N'), ReferenceFrame('A'), ReferenceFrame('B')
    A.orient(N, 'Axis', (theta, N.y))
    B.orient(A, 'Axis', (phi, A.z))
    No, Ao, Bo = Point('No'), Point('Ao'), Point('Bo')
    lA = (lB - h / 2) / 2
    Ao.set_pos(No, lA * A.z)
    Bo.set_pos(No, lB * A.z)
    A.set_ang_vel(N, omega * N.y)
    B.set_ang_vel(A, alpha * A.z)
    No.set_vel(N, 0)
    Ao.v2pt_theory(No, N, A)
    Bo.v2pt_theory(No, N, A)
    IAxx = sympy.S(1) / 12 * mA * (2 * lA)**2
    IA = (inertia(A, IAxx, IAxx, 0), Ao)
    IB = (inertia(B, sympy.S(1) / 12 * mB * h**2, sympy.S(1) / 12 * mB * (w**2 + h**2), sympy.S(1) / 12 * mB * w**2), Bo)
    rod = RigidBody('rod', Ao, A, mA, IA)
    plate = RigidBody('plate', Bo, B, mB, IB)
    loads = [(Ao, mA * g * N.z), (Bo, mB * g * N.z)]
    kane = KanesMethod(N, q_ind=(theta, phi), u_ind=(omega, alpha), kd_eqs=(omega - theta.diff(), alpha - phi.diff()))
    fr, frstar = kane.kanes_equations((rod, plate), loads=loads)
    constants = {mA: 0.01, mB: 0.1, lB: 0.2, w: 0.2, h: 0.1, g: 9.81}
    rows = []
    for _ in range(4):
        qv = [rng.uniform(-3, 3) for _ in range(2)]
        uv = [rng.uniform(-3, 3) for _ in range(2)]
        ud = [rng.uniform(-3, 3) for _ in range(2)]
        values = {k: sympy.Float(v, DIGITS) for k, v in constants.items()}
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip([theta, phi, omega, alpha], qv + uv)})
        values = with_rates(values, [omega, alpha], ud)
        vec = lambda x: [num(e) for e in evaluate(x, values)]
        rows.append({"q": qv, "u": uv, "ud": ud, "fr": vec(fr), "frstar": vec(frstar)})
    return {"constants": {str(k): v for k, v in constants.items()}, "states": rows}


def as_text(v):
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, dict):
        return {k: as_text(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [as_text(x) for x in v]
    return v


print(json.dumps(as_text({
    "provenance": "SymPy " + sympy.__version__ + ", tests/reference/make_edges.py",
    "kane5_disc": kane5_disc(),
    "two_methods": two_methods(),
    "test_aux": test_aux(),
    "chaos_frstar": chaos_frstar(),
}), indent=1))
