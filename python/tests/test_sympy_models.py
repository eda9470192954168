"""SymPy models in, compiled: ``rudy.generate_ode_function`` on models
derived in SymPy as PyDy's users derive them, against PyDy 0.9.4's own
generated rhs (Cython for the chaos pendulum, the multi mass-spring-damper,
the 10-link pendulum on a cart and Astrobee; PyDy's lambdify generator for
the bicycle and for Lagrange's and System's routes), odeint trajectories, pickling, batches and bad input."""

import concurrent.futures
import pickle

import numpy as np
import pytest

import rudy

sm = pytest.importorskip("sympy")
me = pytest.importorskip("sympy.physics.mechanics")
pytest.importorskip("pydy")
from pydy.codegen.ode_function_generators import generate_ode_function as pydy_ode  # noqa: E402


def chaos_kane():
    """The seed's chaos pendulum (1.13), as the seed derives it."""
    theta, phi, omega, alpha = me.dynamicsymbols("theta phi omega alpha")
    mA, mB, lB, w, h, g = sm.symbols("mA mB lB w h g")
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (theta, N.y))
    B = A.orientnew("B", "Axis", (phi, A.z))
    A.set_ang_vel(N, omega * N.y)
    B.set_ang_vel(A, alpha * A.z)
    lA = (lB - h / 2) / 2
    No = me.Point("No")
    No.set_vel(N, 0)
    Ao = No.locatenew("Ao", lA * A.z)
    Bo = No.locatenew("Bo", lB * A.z)
    Ao.v2pt_theory(No, N, A)
    Bo.v2pt_theory(No, N, A)
    IA = mA * (2 * lA) ** 2 / 12
    rod = me.RigidBody("rod", Ao, A, mA, (me.inertia(A, IA, IA, 0), Ao))
    plate = me.RigidBody("plate", Bo, B, mB,
                         (me.inertia(B, mB * h ** 2 / 12, mB * (w ** 2 + h ** 2) / 12, mB * w ** 2 / 12), Bo))
    kane = me.KanesMethod(N, [theta, phi], [omega, alpha], kd_eqs=[omega - theta.diff(), alpha - phi.diff()])
    kane.kanes_equations([rod, plate], [(Ao, mA * g * N.z), (Bo, mB * g * N.z)])
    return kane, [theta, phi], [omega, alpha], [mA, mB, lB, w, h, g]


@pytest.fixture(scope="module")
def chaos():
    kane, q, u, c = chaos_kane()
    args = (kane.forcing_full, q, u, c)
    return kane, q, u, c, rudy.generate_ode_function(*args, mass_matrix=kane.mass_matrix_full)


def test_the_chaos_pendulum_from_sympy_is_pydys_cython_rhs(chaos):
    pytest.importorskip("Cython")
    from scipy.integrate import odeint
    kane, q, u, c, f = chaos
    assert f.states == ["theta", "phi", "omega", "alpha"] and f.constants == ["mA", "mB", "lB", "w", "h", "g"]
    assert f.is_compiled
    cython = pydy_ode(kane.forcing_full, q, u, c, mass_matrix=kane.mass_matrix_full, generator="cython")
    rng = np.random.default_rng(20261222)
    for _ in range(20):
        x = rng.uniform(-2, 2, 4)
        p = np.append(rng.uniform(0.05, 1.0, 5), 9.81)
        want = cython(x, 0.0, p)
        np.testing.assert_allclose(f(x, 0.0, p), want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
    p = np.array([0.01, 0.1, 0.2, 0.2, 0.1, 9.81])
    x0 = np.deg2rad([45.0, 0.5, 0.0, 0.0])
    times = np.linspace(0.0, 10.0, 101)
    ours = odeint(f, x0, times, args=(p,), rtol=1e-12, atol=1e-12)
    theirs = odeint(cython, x0, times, args=(p,), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ours, theirs, atol=1e-8)
    # rudy's own integrator on the same equations.
    np.testing.assert_allclose(f.simulate(x0, times, p, method="dop853", rtol=1e-12, atol=1e-12), theirs, atol=1e-8)


def pydy_system(name):
    from pydy import models
    if name == "mmsd3":
        return models.multi_mass_spring_damper(3, apply_gravity=True, apply_external_forces=True)
    return models.n_link_pendulum_on_cart(10, cart_force=True, joint_torques=False)


@pytest.mark.parametrize("name", ["mmsd3", "pend10"])
def test_pydys_models_full_and_minimal_forms_are_pydys_rhs(name):
    sys = pydy_system(name)
    kane = sys.eom_method
    q, u = list(kane.q), list(kane.u)
    consts, specs = list(sys.constants_symbols), list(sys.specifieds_symbols)
    pytest.importorskip("Cython")
    want_f = pydy_ode(kane.forcing_full, q, u, consts, mass_matrix=kane.mass_matrix_full, specifieds=specs,
                      generator="cython")
    full = rudy.generate_ode_function(kane.forcing_full, q, u, consts, mass_matrix=kane.mass_matrix_full,
                                      specifieds=specs)
    kd = kane.kindiffdict()
    minimal = rudy.generate_ode_function(kane.forcing, q, u, consts, mass_matrix=kane.mass_matrix,
                                         coordinate_derivatives=[kd[qi.diff()] for qi in q], specifieds=specs)
    rng = np.random.default_rng(3)
    for _ in range(10):
        x = rng.uniform(-1, 1, len(q) + len(u))
        p = rng.uniform(0.5, 2.0, len(consts))
        r = rng.uniform(-1, 1, len(specs))
        want = want_f(x, 0.0, r, p)
        for f in (full, minimal):
            np.testing.assert_allclose(f(x, 0.0, r, p), want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
        # Dicts keyed by the SymPy symbols (PyDy's habit) or their names.
        by_symbol = full(x, 0.0, dict(zip(specs, r)), dict(zip(consts, p)))
        by_name = full(x, 0.0, {str(s)[:-3]: v for s, v in zip(specs, r)}, {str(c): v for c, v in zip(consts, p)})
        np.testing.assert_array_equal(by_symbol, by_name)
        np.testing.assert_allclose(by_symbol, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
        # The exact Jacobian against central differences of the rhs.
        jac = full.jacobian(x, 0.0, r, p)
        for j in range(len(x)):
            e = np.zeros(len(x))
            e[j] = 1e-6
            d = (full(x + e, 0.0, r, p) - full(x - e, 0.0, r, p)) / 2e-6
            np.testing.assert_allclose(jac[:, j], d, rtol=1e-5, atol=1e-5)


def bicycle_kane():
    """The seed's Carvallo-Whipple bicycle (1.12) in SymPy, as the seed and
    PyDy's example write it."""
    N = me.ReferenceFrame("N")
    q3, q4, q5, q7 = me.dynamicsymbols("q3 q4 q5 q7")
    u3, u4, u5, u6, u7, u8 = me.dynamicsymbols("u3 u4 u5 u6 u7 u8")
    A = N.orientnew("A", "Axis", (q3, N.z))
    B = A.orientnew("B", "Axis", (q4, A.x))
    C = B.orientnew("C", "Axis", (q5, B.y))
    E = C.orientnew("E", "Axis", (q7, C.z))
    D, F = me.ReferenceFrame("D"), me.ReferenceFrame("F")
    rf, rr, d1, d2, d3, l1, l2, l3, l4, g = sm.symbols("rf rr d1 d2 d3 l1 l2 l3 l4 g")
    mc, md, mee, mf = sm.symbols("mc md me mf")
    ic11, ic22, ic33, ic31 = sm.symbols("ic11 ic22 ic33 ic31")
    id11, id22, ie11, ie22, ie33, ie31, if11, if22 = sm.symbols("id11 id22 ie11 ie22 ie33 ie31 if11 if22")
    T4, T6, T7 = me.dynamicsymbols("T4 T6 T7")
    dn = me.Point("dn")
    do = dn.locatenew("do", -rr * B.z)
    co = do.locatenew("co", l1 * C.x + l2 * C.z)
    ce = do.locatenew("ce", d1 * C.x)
    fo = ce.locatenew("fo", d2 * E.z + d3 * E.x)
    eo = fo.locatenew("eo", l3 * E.x + l4 * E.z)
    fn = fo.locatenew("fn", rf * (E.y.cross(A.z)).cross(E.y).normalize())
    holonomic = [fn.pos_from(dn).dot(A.z)]
    A.set_ang_vel(N, u3 * N.z)
    B.set_ang_vel(A, u4 * A.x)
    C.set_ang_vel(B, u5 * B.y)
    D.set_ang_vel(C, u6 * C.y)
    E.set_ang_vel(C, u7 * C.z)
    F.set_ang_vel(E, u8 * E.y)
    dn.set_vel(N, 0)
    do.v2pt_theory(dn, N, D)
    co.v2pt_theory(do, N, C)
    ce.v2pt_theory(do, N, C)
    fo.v2pt_theory(ce, N, E)
    eo.v2pt_theory(fo, N, E)
    fn.v2pt_theory(fo, N, F)
    nonholonomic = [fn.vel(N).dot(A.x), fn.vel(N).dot(A.z), fn.vel(N).dot(A.y)]
    bodies = [
        me.RigidBody("C", co, C, mc, (me.inertia(C, ic11, ic22, ic33, 0, 0, ic31), co)),
        me.RigidBody("D", do, D, md, (me.inertia(C, id11, id22, id11), do)),
        me.RigidBody("E", eo, E, mee, (me.inertia(E, ie11, ie22, ie33, 0, 0, ie31), eo)),
        me.RigidBody("F", fo, F, mf, (me.inertia(E, if11, if22, if11), fo)),
    ]
    loads = [(co, mc * g * A.z), (do, md * g * A.z), (eo, mee * g * A.z), (fo, mf * g * A.z),
             (C, T4 * A.x - T6 * B.y - T7 * C.z), (D, T6 * C.y), (E, T7 * C.z)]
    kane = me.KanesMethod(N, q_ind=[q3, q4, q7], u_ind=[u4, u6, u7],
                          kd_eqs=[q3.diff() - u3, q4.diff() - u4, q5.diff() - u5, q7.diff() - u7],
                          q_dependent=[q5], configuration_constraints=holonomic,
                          u_dependent=[u3, u5, u8], velocity_constraints=nonholonomic)
    kane.kanes_equations(bodies, loads)
    consts = [d1, d2, d3, g, ic11, ic22, ic31, ic33, id11, id22, ie11, ie22, ie31, ie33, if11, if22,
              l1, l2, l3, l4, mc, md, mee, mf, rf, rr]
    return kane, consts, [T4, T6, T7]


def test_the_bicycles_full_forms_as_pydy_passes_them_are_pydys_rhs():
    kane, consts, specs = bicycle_kane()
    q, u = list(kane.q), list(kane.u)
    want_f = pydy_ode(kane.forcing_full, q, u, consts, mass_matrix=kane.mass_matrix_full, specifieds=specs,
                      generator="lambdify")
    f = rudy.generate_ode_function(kane.forcing_full, q, u, consts, mass_matrix=kane.mass_matrix_full,
                                   specifieds=specs)
    assert f.states == ["q3", "q4", "q7", "q5", "u4", "u6", "u7", "u3", "u5", "u8"]
    rng = np.random.default_rng(12)
    for _ in range(5):
        x = rng.uniform(-0.5, 0.5, 10)
        p = rng.uniform(0.1, 1.0, len(consts))
        r = rng.uniform(-1, 1, 3)
        want = want_f(x, 0.0, r, p)
        np.testing.assert_allclose(f(x, 0.0, r, p), want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_solve_ivp_pickling_processes_and_batches(chaos):
    from scipy.integrate import solve_ivp
    _, _, _, _, f = chaos
    p = np.array([0.01, 0.1, 0.2, 0.2, 0.1, 9.81])
    x0 = np.deg2rad([45.0, 0.5, 0.0, 0.0])
    times = np.linspace(0.0, 2.0, 21)
    ivp = solve_ivp(f.rhs_ivp, (0.0, 2.0), x0, t_eval=times, args=(p,), rtol=1e-12, atol=1e-12, method="DOP853")
    ours = f.simulate(x0, times, p, method="dop853", rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ours, ivp.y.T, atol=1e-8)
    # Pickled as its equations' text and compiled again where unpickled
    # (the same equations, optimized anew: equal to rounding).
    g = pickle.loads(pickle.dumps(f))
    np.testing.assert_allclose(g(x0, 0.0, p), f(x0, 0.0, p), rtol=1e-13, atol=1e-15)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        remote = pool.submit(f.simulate, x0, times, p, method="dop853", rtol=1e-12, atol=1e-12).result()
    np.testing.assert_allclose(remote, ours, rtol=1e-11, atol=1e-12)
    # The library's classes pickle by reference (rudy.ChaosPendulum).
    assert pickle.loads(pickle.dumps(rudy.ChaosPendulum)) is rudy.ChaosPendulum
    # A batch: one run with a zero mass matrix fails alone.
    ps = np.tile(p, (3, 1))
    ps[1, :2] = 0.0
    states, errors = f.simulate_batch(np.tile(x0, (3, 1)), times, ps, method="dop853", rtol=1e-12, atol=1e-12)
    assert errors[0] is None and errors[2] is None
    assert isinstance(errors[1], rudy.SimulationError) and errors[1].run == 1
    np.testing.assert_array_equal(states[0], ours)
    assert np.isnan(states[1]).all()


def test_dask_submits_a_compiled_model_the_natural_way(chaos):
    distributed = pytest.importorskip("dask.distributed")
    _, _, _, _, f = chaos
    p = np.array([0.01, 0.1, 0.2, 0.2, 0.1, 9.81])
    x0s = np.deg2rad([[45.0, 0.5, 0.0, 0.0], [30.0, 1.0, 0.0, 0.0]])
    times = np.linspace(0.0, 1.0, 11)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                                       dashboard_address=None, processes=True)
    with distributed.Client(cluster) as client:
        future = client.submit(f.simulate_batch, x0s, times, p)
        states, errors = future.result(timeout=120)
    cluster.close()
    serial, _ = f.simulate_batch(x0s, times, p)
    assert errors == [None, None]
    np.testing.assert_allclose(states, serial, rtol=1e-11, atol=1e-12)


def test_bad_sympy_input_is_a_clear_error(chaos):
    kane, q, u, c, f = chaos
    t = me.dynamicsymbols._t
    with pytest.raises(ValueError, match="derivative"):
        rudy.generate_ode_function(sm.Matrix([q[0].diff(t), u[0]]), [q[0]], [u[0]], [])
    with pytest.raises(ValueError, match="cannot compile `sinh`"):
        rudy.generate_ode_function(sm.Matrix([u[0], sm.sinh(q[0])]), [q[0]], [u[0]], [])
    with pytest.raises(ValueError, match="depend on `g`, which is not one of the coordinates"):
        rudy.generate_ode_function(kane.forcing_full, q, u, c[:-1], mass_matrix=kane.mass_matrix_full)
    with pytest.raises(ValueError, match="mass matrix must be 4 x 4"):
        rudy.generate_ode_function(kane.forcing_full, q, u, c, mass_matrix=kane.mass_matrix)
    x, p = np.zeros(4), np.ones(6)
    with pytest.raises(KeyError, match="not a constant"):
        f(x, 0.0, {"mA": 1, "mB": 1, "lB": 1, "w": 1, "h": 1, "g": 1, "k": 2})
    with pytest.raises(ValueError, match="h is for 'rk4'"):
        f.simulate(x, [0.0, 1.0], p, h=0.01)
    with pytest.raises(ValueError, match="positive"):
        f.simulate(x, [0.0, 1.0], p, method="rk4", h=-1.0)
    with pytest.raises(ValueError, match="shape"):
        f(np.zeros(3), 0.0, p)


def test_compile_kane_takes_kanes_lagranges_methods_and_pydys_system():
    # KanesMethod: constants sorted by name unless given.
    kane, q, u, c = chaos_kane()
    f = rudy.compile_kane(kane)
    assert f.constants == ["g", "h", "lB", "mA", "mB", "w"] and f.specifieds == []
    want_f = pydy_ode(kane.forcing_full, q, u, sorted(c, key=str), mass_matrix=kane.mass_matrix_full,
                      generator="lambdify")
    x, p = np.array([0.3, -0.2, 0.5, 0.1]), np.array([9.81, 0.1, 0.2, 0.01, 0.1, 0.2])
    np.testing.assert_allclose(f(x, 0.0, p), want_f(x, 0.0, p), rtol=1e-12)
    # LagrangesMethod: a pendulum on a spring (q and q' the states).
    r, th = me.dynamicsymbols("r theta")
    m, k, g, l0 = sm.symbols("m k g l0")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    A = N.orientnew("A", "Axis", (th, N.z))
    P = O.locatenew("P", r * A.x)
    P.set_vel(N, P.pos_from(O).dt(N))
    bob = me.Particle("bob", P, m)
    bob.potential_energy = k * (r - l0) ** 2 / 2 - m * g * r * sm.cos(th)
    lm = me.LagrangesMethod(me.Lagrangian(N, bob), [r, th])
    lm.form_lagranges_equations()
    f = rudy.compile_kane(lm)
    assert f.states == ["r", "theta", "r_dot", "theta_dot"] and f.constants == ["g", "k", "l0", "m"]
    qd = [r.diff(), th.diff()]
    want_f = pydy_ode(lm.forcing_full, [r, th], qd, [g, k, l0, m], mass_matrix=lm.mass_matrix_full,
                      generator="lambdify")
    x, p = np.array([1.2, 0.4, -0.3, 0.7]), np.array([9.81, 30.0, 1.0, 0.5])
    np.testing.assert_allclose(f(x, 0.0, p), want_f(x, 0.0, p), rtol=1e-12)
    # PyDy's System: its constants and specifieds.
    from pydy import models
    sys_ = models.n_link_pendulum_on_cart(3, cart_force=True, joint_torques=False)
    f = rudy.compile_kane(sys_)
    consts = sorted(sys_.constants_symbols, key=str)
    assert f.constants == [str(c) for c in consts] and f.specifieds == ["F"]
    k = sys_.eom_method
    want_f = pydy_ode(k.forcing_full, list(k.q), list(k.u), consts, mass_matrix=k.mass_matrix_full,
                      specifieds=list(sys_.specifieds_symbols), generator="lambdify")
    x, p, rr = np.linspace(-0.5, 0.5, 8), np.linspace(0.5, 1.5, len(consts)), np.array([0.3])
    np.testing.assert_allclose(f(x, 0.0, rr, p), want_f(x, 0.0, rr, p), rtol=1e-12, atol=1e-12)


def test_the_library_classes_take_sympy_keys_and_refuse_what_they_would_drop():
    kane, q, u, c = chaos_kane()
    C = rudy.ChaosPendulum
    x = np.array([0.3, -0.2, 0.5, 0.1])
    p = dict(mA=0.01, mB=0.1, lB=0.2, w=0.2, h=0.1, g=9.81)
    by_symbol = {s: p[str(s)] for s in c}
    np.testing.assert_array_equal(C.rhs(x, 0.0, by_symbol), C.rhs(x, 0.0, p))
    with pytest.raises(ValueError, match="complex"):
        C.rhs(x + 1j, 0.0, p)
    from scipy.integrate import solve_ivp
    sol = solve_ivp(C.rhs_ivp, (0.0, 1.0), x, args=(p,), rtol=1e-10, atol=1e-10, t_eval=[1.0])
    np.testing.assert_allclose(sol.y[:, -1], C.simulate(x, [0.0, 1.0], p, rtol=1e-10, atol=1e-10)[0][-1], atol=1e-7)
    with pytest.raises(ValueError, match="h is for 'rk4'"):
        C.simulate(x, [0.0, 1.0], p, h=0.01)
    with pytest.raises(ValueError, match="positive"):
        C.simulate(x, [0.0, 1.0], p, method="rk4", h=0.0)
    # One SimulationError for the library's classes and compiled models.
    f = rudy.compile_kane(kane)
    with pytest.raises(rudy.SimulationError):
        f.simulate(x, [0.0, 1.0], np.zeros(6))


def test_a_library_batch_can_return_its_failed_runs_beside_the_others():
    C = rudy.ChaosPendulum
    p = np.array([0.01, 0.1, 0.2, 0.2, 0.1, 9.81])
    ps = np.tile(p, (3, 1))
    ps[2, :2] = 0.0
    x0s = np.tile(np.deg2rad([45.0, 0.5, 0.0, 0.0]), (3, 1))
    times = np.linspace(0.0, 1.0, 11)
    with pytest.raises(rudy.SimulationError, match="run 2"):
        C.simulate_batch(x0s, times, ps)
    states, outputs, errors = C.simulate_batch(x0s, times, ps, errors="return")
    serial, _ = C.simulate(x0s[0], times, p)
    np.testing.assert_array_equal(states[0], serial)
    np.testing.assert_array_equal(states[1], serial)
    assert np.isnan(states[2]).all() and errors[:2] == [None, None] and errors[2].run == 2


def test_help_reads_like_pydys():
    doc = rudy.ChaosPendulum.__doc__
    assert doc.startswith("A slender rod on a revolute joint")
    assert "mA: mass of the rod [kg]" in doc and "g: acceleration of gravity [m/s^2]" in doc
    assert "rhs(x, t, p)" in doc
    assert "Specifieds (r), in array order:\n    T4:" in rudy.CarvalloWhipple.__doc__
    assert "generate_ode_function" in rudy.generate_ode_function.__doc__
    assert "odeint" in rudy.OdeFunction.__doc__


def test_astrobee_from_pydys_documentation_is_pydys_cython_rhs():
    """PyDy's documentation 1.11 (Astrobee), as written there
    (tests/reference/make_reference.py), through compile_kane, against
    PyDy's Cython rhs with the same constants and specifieds."""
    pytest.importorskip("Cython")
    import os
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tests", "reference"))
    import make_reference
    kane = make_reference.astrobee()["kane"]
    f = rudy.compile_kane(kane)
    q, u = list(kane.q), list(kane.u)
    t = me.dynamicsymbols._t
    consts = sorted((kane.forcing_full.free_symbols | kane.mass_matrix_full.free_symbols) - {t}, key=str)
    specs = sorted(me.find_dynamicsymbols(kane.forcing_full, exclude=q + u), key=str)
    assert f.constants == [str(c) for c in consts] and f.specifieds == [str(s)[:-3] for s in specs]
    cython = pydy_ode(kane.forcing_full, q, u, consts, mass_matrix=kane.mass_matrix_full, specifieds=specs,
                      generator="cython")
    rng = np.random.default_rng(11)
    for _ in range(10):
        x = rng.uniform(-0.5, 0.5, len(q) + len(u))
        p = rng.uniform(0.1, 8.0, len(consts))
        r = rng.uniform(-1, 1, len(specs))
        want = cython(x, 0.0, r, p)
        np.testing.assert_allclose(f(x, 0.0, r, p), want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def multidof_kane():
    """The seed's multi degree of freedom holonomic system (1.17), as the
    seed writes it (its speeds' definitions solved for the q's)."""
    q1, q2, q3, u1, u2, u3, F, T = me.dynamicsymbols("q1, q2, q3, u1, u2, u3, F, T")
    k, c, ma, mb, mc, IB_bo, l, kT, g = sm.symbols("k, c, m_a, m_b, m_c, I_{B_bo}, l, k_T, g")
    N = me.ReferenceFrame("N")
    B = N.orientnew("B", "Axis", (q2, N.z))
    C = B.orientnew("C", "Axis", (q3, N.z))
    O = me.Point("O")
    Pab = O.locatenew("P_{ab}", q1 * N.x)
    Bo = Pab.locatenew("B_o", -2 * l / 3 * B.y)
    Pbc = Pab.locatenew("P_{bc}", -l * B.y)
    Pc = Pbc.locatenew("P_c", -l * C.y)
    O.set_vel(N, 0)
    Pab.set_vel(N, Pab.pos_from(O).dt(N))
    Bo.v2pt_theory(Pab, N, B)
    Pbc.v2pt_theory(Pab, N, B)
    Pc.v2pt_theory(Pbc, N, C)
    kdes = [Pab.vel(N).dot(N.x) - u1, Bo.vel(N).dot(B.x) - u2, C.ang_vel_in(B).dot(B.z) - u3]
    qdots = sm.solve(kdes, [q1.diff(), q2.diff(), q3.diff()])
    Pab.set_vel(N, Pab.vel(N).subs(qdots))
    Bo.set_vel(N, Bo.vel(N).subs(qdots).express(B))
    Pc.set_vel(N, Pc.vel(N).subs(qdots))
    B.set_ang_vel(N, B.ang_vel_in(N).subs(qdots))
    C.set_ang_vel(B, u3 * N.z)
    block = me.Particle("block", Pab, ma)
    pendulum = me.RigidBody("pendulum", Bo, B, mb, (me.inertia(B, 0, 0, IB_bo), Bo))
    bob = me.Particle("bob", Pc, mc)
    loads = [(Pab, (F - k * q1 - c * qdots[q1.diff()]) * N.x), (Bo, -mb * g * N.y), (Pc, -mc * g * N.y),
             (B, (T + kT * q3) * N.z), (C, -kT * q3 * N.z)]
    kane = me.KanesMethod(N, [q1, q2, q3], [u1, u2, u3], kd_eqs=kdes)
    kane.kanes_equations([block, pendulum, bob], loads)
    return kane, [IB_bo, c, g, k, kT, l, ma, mb, mc], [F, T]


def test_the_multi_dof_system_with_braced_names_is_pydys_cython_rhs_and_pickles():
    pytest.importorskip("Cython")
    kane, consts, specs = multidof_kane()
    q, u = list(kane.q), list(kane.u)
    f = rudy.generate_ode_function(kane.forcing_full, q, u, consts, mass_matrix=kane.mass_matrix_full,
                                   specifieds=specs)
    assert f.constants == ["I_{B_bo}", "c", "g", "k", "k_T", "l", "m_a", "m_b", "m_c"]
    cython = pydy_ode(kane.forcing_full, q, u, consts, mass_matrix=kane.mass_matrix_full, specifieds=specs,
                      generator="cython")
    g = pickle.loads(pickle.dumps(f))
    rng = np.random.default_rng(17)
    for _ in range(10):
        x = rng.uniform(-1, 1, 6)
        p = rng.uniform(0.2, 2.0, 9)
        r = rng.uniform(-1, 1, 2)
        want = cython(x, 0.0, r, p)
        for h in (f, g):
            np.testing.assert_allclose(h(x, 0.0, r, p), want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_robots_from_urdf_have_pinocchios_aba_and_rnea(name):
    """`rudy.read_urdf` on the UR5 and the Panda of example-robot-data
    (vendored in tests/reference/urdf/) against Pinocchio's `aba` under
    seeded torques and `rnea` (tests/reference/make_pinocchio.py)."""
    import json
    import os
    root = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "reference")
    with open(os.path.join(root, "pinocchio", name + ".json")) as fh:
        pin = json.load(fh)
    f, joints = rudy.read_urdf(os.path.join(root, "urdf", name + ".urdf"))
    assert joints == pin["joints"] and f.constants == ["g"]
    assert f.specifieds == [f"tau{k}" for k in range(len(joints))]
    for point in pin["points"]:
        q, v, a = (np.array(point[k], dtype=float) for k in ("q", "v", "a"))
        x = np.concatenate([q, v])
        want = np.array(point["aba_torque"], dtype=float)
        got = f(x, 0.0, np.array(point["torque"], dtype=float), [9.81])[len(q):]
        np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-10)
        tau = f.inverse_dynamics(x, a, np.zeros(len(q)), [9.81])
        np.testing.assert_allclose(tau, np.array(point["rnea"], dtype=float), rtol=1e-10, atol=1e-10)
    g = pickle.loads(pickle.dumps(f))
    np.testing.assert_allclose(g(x, 0.0, np.zeros(len(q)), [9.81]), f(x, 0.0, np.zeros(len(q)), [9.81]), rtol=1e-12)
