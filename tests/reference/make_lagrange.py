"""Reference values for constraint forces, auxiliary speeds and Lagrange's
method (issue 23), computed with SymPy 1.14's own mechanics classes on the
models of its test suite (sympy/physics/mechanics/tests/test_kane.py's
test_aux, test_lagrange.py's test_nonminimal_pendulum, test_dub_pen,
test_rolling_disc and test_disc_on_an_incline_plane, test_lagrange2.py's
test_lagrange_2forces, test_kane2.py's test_aux_dep), at seeded states, to 30
digits.

    python3 make_lagrange.py > lagrange.json

Each case lists its constants and, per state, the state x = [q, q'] (or
[q, u]), the state derivative, and where the case has them the multipliers
(`LagrangesMethod.solve_multipliers`'s sign: eom = M q'' - f + A^T lam), the
augmented mass matrix and forcing (`mass_matrix_full`, `forcing_full`), or
the unknown forces solved from `KanesMethod.auxiliary_eqs`.
"""

import json
import random

import sympy
from sympy import Matrix, cos, sin, symbols, pi
from sympy.physics.mechanics import (KanesMethod, LagrangesMethod, Lagrangian, Particle, Point,
                                     ReferenceFrame, RigidBody, dot, dynamicsymbols, inertia)

DIGITS = 30
rng = random.Random(20261216)


def num(x):
    return float(sympy.N(x, DIGITS))


def evaluate(expr, values):
    return expr.xreplace(values).evalf(DIGITS)


def lagrange_case(lm, q, constants, states, t=dynamicsymbols._t):
    """rhs, multipliers and augmented matrices of a LagrangesMethod at states."""
    qd = [x.diff(t) for x in q]
    qdd = [x.diff(t, 2) for x in q]
    n = len(q)
    rows = []
    mmf, ff = lm.mass_matrix_full, lm.forcing_full
    for x in states:
        values = dict(constants)
        # Second derivatives first: xreplace of q would touch them.
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(qd, x[n:])})
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(q, x[:n])})
        mm = evaluate(mmf, values)
        f = evaluate(ff, values)
        sol = mm.LUsolve(f)
        row = {"x": x, "xd": [num(v) for v in sol[: 2 * n]]}
        if lm.lam_vec.shape[0] > 0:
            lam = lm.solve_multipliers(op_point=values, sol_type="Matrix")
            row["multipliers"] = [num(v) for v in lam]
            row["mass_matrix_full"] = [[num(v) for v in mm.row(i)] for i in range(mm.rows)]
            row["forcing_full"] = [num(v) for v in f]
        rows.append(row)
    return rows


def nonminimal_pendulum():
    q1, q2 = dynamicsymbols("q1:3")
    L, m, g = symbols("L m g")
    N = ReferenceFrame("N")
    pN = Point("N*")
    pN.set_vel(N, 0)
    P = pN.locatenew("P1", q1 * N.x + q2 * N.y)
    P.set_vel(N, P.pos_from(pN).dt(N))
    pP = Particle("pP", P, m)
    lm = LagrangesMethod(Lagrangian(N, pP), [q1, q2], hol_coneqs=Matrix([q1**2 + q2**2 - L**2]),
                         forcelist=[(P, m * g * N.x)], frame=N)
    lm.form_lagranges_equations()
    constants = {L: 0.7, m: 1.3, g: 9.8}
    states = []
    for _ in range(3):
        th, w = rng.uniform(-3, 3), rng.uniform(-3, 3)
        l = constants[L]
        states.append([l * float(cos(th)), l * float(sin(th)), -l * w * float(sin(th)), l * w * float(cos(th))])
    return {"constants": {"L": 0.7, "m": 1.3, "g": 9.8}, "states": lagrange_case(lm, [q1, q2], constants, states)}


def disc_on_incline():
    y, theta = dynamicsymbols("y theta")
    yd = y.diff()
    m, g, R, l, alpha = symbols("m g R l alpha")
    N = ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [pi / 2 - alpha, N.z])
    B = A.orientnew("B", "Axis", [-theta, A.z])
    Do = Point("Do")
    Do.set_vel(N, yd * A.x)
    I = m * R**2 / 2 * B.z | B.z
    D = RigidBody("D", Do, B, m, (I, Do))
    D.potential_energy = m * g * (l - y) * sin(alpha)
    lm = LagrangesMethod(Lagrangian(N, D), [y, theta], hol_coneqs=[y - R * theta])
    lm.form_lagranges_equations()
    c = {"m": 2.1, "g": 9.81, "R": 0.4, "l": 3.0, "alpha": 0.35}
    constants = {m: c["m"], g: c["g"], R: c["R"], l: c["l"], alpha: c["alpha"]}
    states = []
    for _ in range(3):
        th, w = rng.uniform(-3, 3), rng.uniform(-3, 3)
        states.append([c["R"] * th, th, c["R"] * w, w])
    return {"constants": c, "states": lagrange_case(lm, [y, theta], constants, states)}


def double_pendulum():
    q1, q2 = dynamicsymbols("q1 q2")
    q1d, q2d = dynamicsymbols("q1 q2", 1)
    l, m, g = symbols("l m g")
    N = ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [q1, N.z])
    B = N.orientnew("B", "Axis", [q2, N.z])
    A.set_ang_vel(N, q1d * A.z)
    B.set_ang_vel(N, q2d * A.z)
    O = Point("O")
    P = O.locatenew("P", l * A.x)
    R = P.locatenew("R", l * B.x)
    O.set_vel(N, 0)
    P.v2pt_theory(O, N, A)
    R.v2pt_theory(P, N, B)
    ParP = Particle("ParP", P, m)
    ParR = Particle("ParR", R, m)
    ParP.potential_energy = -m * g * l * cos(q1)
    ParR.potential_energy = -m * g * l * cos(q1) - m * g * l * cos(q2)
    lm = LagrangesMethod(Lagrangian(N, ParP, ParR), [q1, q2])
    lm.form_lagranges_equations()
    c = {"l": 0.9, "m": 1.7, "g": 9.81}
    states = [[rng.uniform(-3, 3) for _ in range(4)] for _ in range(3)]
    return {"constants": c, "states": lagrange_case(lm, [q1, q2], {l: 0.9, m: 1.7, g: 9.81}, states)}


def rolling_disc_lagrange():
    q1, q2, q3 = dynamicsymbols("q1 q2 q3")
    r, m, g = symbols("r m g")
    N = ReferenceFrame("N")
    Y = N.orientnew("Y", "Axis", [q1, N.z])
    L = Y.orientnew("L", "Axis", [q2, Y.x])
    R = L.orientnew("R", "Axis", [q3, L.y])
    C = Point("C")
    C.set_vel(N, 0)
    Dmc = C.locatenew("Dmc", r * L.z)
    Dmc.v2pt_theory(C, N, R)
    I = inertia(L, m / 4 * r**2, m / 2 * r**2, m / 4 * r**2)
    BodyD = RigidBody("BodyD", Dmc, R, m, (I, Dmc))
    BodyD.potential_energy = -m * g * r * cos(q2)
    lm = LagrangesMethod(Lagrangian(N, BodyD), [q1, q2, q3])
    lm.form_lagranges_equations()
    c = {"r": 0.3, "m": 2.0, "g": 9.81}
    states = [[rng.uniform(-1, 1) for _ in range(6)] for _ in range(3)]
    return {"constants": c, "states": lagrange_case(lm, [q1, q2, q3], {r: 0.3, m: 2.0, g: 9.81}, states)}


def two_forces():
    q1, q2 = dynamicsymbols("q1, q2")
    q1d, q2d = dynamicsymbols("q1, q2", 1)
    m, k, nu = symbols("m, k, nu")
    N = ReferenceFrame("N")
    O = Point("O")
    P1 = O.locatenew("P1", q1 * N.x)
    P1.set_vel(N, q1d * N.x)
    P2 = O.locatenew("P1", q2 * N.x)
    P2.set_vel(N, q2d * N.x)
    pP1 = Particle("pP1", P1, m)
    pP1.potential_energy = k * q1**2 / 2
    pP2 = Particle("pP2", P2, m)
    pP2.potential_energy = k * (q1 - q2) ** 2 / 2
    forcelist = [(P1, -nu * q1d * N.x), (P2, -nu * q2d * N.x)]
    lm = LagrangesMethod(Lagrangian(N, pP1, pP2), (q1, q2), forcelist=forcelist, frame=N)
    lm.form_lagranges_equations()
    c = {"m": 1.5, "k": 20.0, "nu": 0.3}
    states = [[rng.uniform(-1, 1) for _ in range(4)] for _ in range(3)]
    return {"constants": c, "states": lagrange_case(lm, [q1, q2], {m: 1.5, k: 20.0, nu: 0.3}, states)}


def rolling_disc_aux():
    """test_aux's rolling disc with a third auxiliary speed along Y.z (the
    normal force), the unknown forces solved from auxiliary_eqs."""
    q1, q2, q3, u1, u2, u3 = dynamicsymbols("q1 q2 q3 u1 u2 u3")
    u4, u5, u6, f1, f2, f3 = dynamicsymbols("u4 u5 u6 f1 f2 f3")
    r, m, g = symbols("r m g")
    t = dynamicsymbols._t
    N = ReferenceFrame("N")
    Y = N.orientnew("Y", "Axis", [q1, N.z])
    L = Y.orientnew("L", "Axis", [q2, Y.x])
    R = L.orientnew("R", "Axis", [q3, L.y])
    w_R_N_qd = R.ang_vel_in(N)
    R.set_ang_vel(N, u1 * L.x + u2 * L.y + u3 * L.z)
    C = Point("C")
    C.set_vel(N, u4 * L.x + u5 * (Y.z ^ L.x) + u6 * Y.z)
    Dmc = C.locatenew("Dmc", r * L.z)
    Dmc.v2pt_theory(C, N, R)
    I = inertia(L, m / 4 * r**2, m / 2 * r**2, m / 4 * r**2)
    kd = [dot(R.ang_vel_in(N) - w_R_N_qd, uv) for uv in L]
    forces = [(Dmc, -m * g * Y.z), (C, f1 * L.x + f2 * (Y.z ^ L.x) + f3 * Y.z)]
    body = RigidBody("BodyD", Dmc, R, m, (I, Dmc))
    km = KanesMethod(N, q_ind=[q1, q2, q3], u_ind=[u1, u2, u3], kd_eqs=kd, u_auxiliary=[u4, u5, u6])
    km.kanes_equations([body], forces)
    aux = km.auxiliary_eqs
    kdd = km.kindiffdict()
    c = {"r": 0.3, "m": 2.0, "g": 9.81}
    constants = {r: 0.3, m: 2.0, g: 9.81}
    q, u = [q1, q2, q3], [u1, u2, u3]
    ud = [x.diff(t) for x in u]
    rows = []
    for _ in range(3):
        x = [rng.uniform(-1, 1) for _ in range(6)]
        values = dict(constants)
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(u, x[3:])})
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(q, x[:3])})
        mm = evaluate(km.mass_matrix_full, values)
        f = evaluate(km.forcing_full, values)
        sol = mm.LUsolve(f)
        e = aux.xreplace({k: v for k, v in kdd.items()})
        e = e.xreplace(dict(zip(ud, sol[3:]))).xreplace(values)
        fs = sympy.solve(list(e), [f1, f2, f3], dict=True)[0]
        rows.append({"x": x, "xd": [num(v) for v in sol], "reactions": [num(fs[f1]), num(fs[f2]), num(fs[f3])]})
    return {"constants": c, "states": rows}


def rolling_disc_aux_dep():
    """test_aux_dep's rolling disc: dependent height and center velocity,
    the auxiliary speeds in the velocity constraints; the contact force
    (Fx, Fy, Fz) from auxiliary_eqs."""
    from sympy import solve
    from sympy.physics.mechanics import cross
    r, m, g, I, J = symbols("r m g I J")
    Fx, Fy, Fz = symbols("Fx Fy Fz")
    t = dynamicsymbols._t
    q = dynamicsymbols("q:4")
    qd = [qi.diff(t) for qi in q]
    u = dynamicsymbols("u:6")
    ua = dynamicsymbols("ua:3")
    N = ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [q[0], N.z])
    B = A.orientnew("B", "Axis", [q[1], A.x])
    C = B.orientnew("C", "Axis", [q[2], B.y])
    C.set_ang_vel(N, u[0] * B.x + u[1] * B.y + u[2] * B.z)
    P = Point("P")
    P.set_vel(N, ua[0] * A.x + ua[1] * A.y + ua[2] * A.z)
    O = P.locatenew("O", q[3] * A.z + r * sin(q[1]) * A.y)
    O.set_vel(N, u[3] * A.x + u[4] * A.y + u[5] * A.z)
    w_c_n_qd = qd[0] * A.z + qd[1] * B.x + qd[2] * B.y
    v_o_n_qd = O.pos_from(P).diff(t, A) + cross(A.ang_vel_in(N), O.pos_from(P))
    kindiffs = Matrix([dot(w_c_n_qd - C.ang_vel_in(N), uv) for uv in B] + [dot(v_o_n_qd - O.vel(N), A.z)])
    f_c = Matrix([dot(-r * B.z, A.z) - q[3]])
    f_v = Matrix([dot(O.vel(N) - (P.vel(N) + cross(C.ang_vel_in(N), O.pos_from(P))), ai).expand() for ai in A])
    disc = RigidBody("disc", O, C, m, (inertia(B, I, J, I), O))
    forces = [(O, m * g * A.z), (P, Fx * A.x + Fy * A.y + Fz * A.z)]
    km = KanesMethod(N, q_ind=q[:3], u_ind=u[:3], kd_eqs=kindiffs, q_dependent=q[3:],
                     configuration_constraints=f_c, u_dependent=u[3:], velocity_constraints=f_v, u_auxiliary=ua)
    km.kanes_equations([disc], forces)
    aux = km.auxiliary_eqs
    kdd = km.kindiffdict()
    c = {"r": 0.3, "m": 2.0, "g": 9.81, "I": 0.045, "J": 0.09}
    constants = {r: 0.3, m: 2.0, g: 9.81, I: 0.045, J: 0.09}
    ud = [x.diff(t) for x in u]
    zero_aux = dict.fromkeys([x.diff(t) for x in ua] + list(ua), 0)
    rows = []
    for _ in range(3):
        qs = [rng.uniform(-1, 1) for _ in range(3)]
        qs.append(-0.3 * float(cos(qs[1])))
        us = [rng.uniform(-1, 1) for _ in range(3)]
        values = dict(constants)
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(u[:3], us)})
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(q, qs)})
        dep = solve([e.xreplace(zero_aux).xreplace(values) for e in f_v], u[3:], dict=True)[0]
        us = us + [num(dep[x]) for x in u[3:]]
        values.update({a: sympy.Float(b, DIGITS) for a, b in zip(u[3:], us[3:])})
        mm = evaluate(km.mass_matrix_full.xreplace(zero_aux), values)
        f = evaluate(km.forcing_full.xreplace(zero_aux), values)
        sol = mm.LUsolve(f)
        assert all(not v.free_symbols for v in sol), [v.free_symbols for v in sol]
        e = aux.xreplace(kdd).xreplace(dict(zip(ud, sol[4:]))).xreplace(zero_aux).xreplace(values)
        fs = sympy.solve(list(e), [Fx, Fy, Fz], dict=True)[0]
        rows.append({"x": qs + us, "xd": [num(v) for v in sol], "reactions": [num(fs[Fx]), num(fs[Fy]), num(fs[Fz])]})
    return {"constants": c, "states": rows}


def as_text(v):
    """Floats as their shortest round-trip text (the test's reader parses
    them exactly)."""
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, dict):
        return {k: as_text(x) for k, x in v.items()}
    if isinstance(v, list):
        return [as_text(x) for x in v]
    return v


print(json.dumps(as_text({
    "provenance": "SymPy " + sympy.__version__ + ", tests/reference/make_lagrange.py",
    "nonminimal_pendulum": nonminimal_pendulum(),
    "disc_on_incline": disc_on_incline(),
    "double_pendulum": double_pendulum(),
    "rolling_disc_lagrange": rolling_disc_lagrange(),
    "two_forces": two_forces(),
    "rolling_disc_aux": rolling_disc_aux(),
    "rolling_disc_aux_dep": rolling_disc_aux_dep(),
}), indent=1))
