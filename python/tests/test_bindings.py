"""rudy's Python module against PyDy: the reference values of
``tests/reference/pydy/*.json`` (PyDy 0.9.4's generated functions at seeded
points and its odeint trajectory), PyDy's own Cython ``rhs`` where PyDy is
installed, batches against serial runs, and bad input."""

import json
import math
import os

import numpy as np
import pytest

import rudy

REFERENCE = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "reference", "pydy")


def reference(name):
    with open(os.path.join(REFERENCE, name + ".json")) as f:
        return json.load(f)


def plain(name):
    return name[:-3] if name.endswith("(t)") else name


def floats(values):
    return np.array(values, dtype=float)


MODELS = [("chaos", rudy.ChaosPendulum), ("pend10", rudy.Pend10), ("bicycle", rudy.CarvalloWhipple)]


@pytest.mark.parametrize("name,model", MODELS)
def test_rhs_mass_matrix_and_forcing_equal_pydys(name, model):
    r = reference(name)
    assert [plain(s) for s in r["states"]] == model.states
    constants = [plain(c) for c in r["constants"]]
    specifieds = [plain(s) for s in r["specifieds"]]
    for point in r["points"]:
        x = floats(point["state"])
        p = dict(zip(constants, floats(point["constants"])))
        if specifieds:
            rr = dict(zip(specifieds, floats(point["specifieds"])))
            dx = model.rhs(x, 0.0, rr, p)
        else:
            rr = None
            dx = model.rhs(x, 0.0, p)
        np.testing.assert_allclose(dx, floats(point["rhs"]), rtol=1e-10, atol=1e-12)
        if name == "bicycle":
            # Its dependent speeds are eliminated: the full matrices are not PyDy's.
            continue
        args = (rr, p) if specifieds else (p,)
        np.testing.assert_allclose(model.mass_matrix_full(x, *args), floats(point["mass_matrix_full"]), rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(model.forcing_full(x, *args), floats(point["forcing_full"]), rtol=1e-10, atol=1e-12)


def chaos_reference_run():
    t = reference("chaos")["trajectory"]
    constants = [plain(c) for c in reference("chaos")["constants"]]
    p = dict(zip(constants, floats(t["constants"])))
    return p, floats(t["x0"]), floats(t["times"]), floats(t["states"])


def test_odeint_on_rudys_rhs_matches_pydys_trajectory():
    from scipy.integrate import odeint

    p, x0, times, states = chaos_reference_run()
    # PyDy's own run: odeint (LSODA) at rtol = atol = 1e-12 with its Cython rhs.
    ours = odeint(rudy.ChaosPendulum.rhs, x0, times, args=(p,), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ours, states, rtol=0, atol=1e-8)
    # The array form of p, in the model's constant order, is the same call.
    p_array = [p[n] for n in rudy.ChaosPendulum.constants]
    again = odeint(rudy.ChaosPendulum.rhs, x0, times, args=(None, p_array), rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(again, ours)


def test_solve_ivp_and_simulate_match_pydys_trajectory():
    from scipy.integrate import solve_ivp

    p, x0, times, states = chaos_reference_run()
    sol = solve_ivp(lambda t, x: rudy.ChaosPendulum.rhs(x, t, p), (times[0], times[-1]), x0, t_eval=times,
                    method="DOP853", rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(sol.y.T, states, rtol=0, atol=1e-8)
    ours, outputs = rudy.ChaosPendulum.simulate(x0, times, p, method="dop853", rtol=1e-12, atol=1e-12)
    assert ours.shape == (len(times), 4) and outputs.shape == (len(times), 3)
    np.testing.assert_allclose(ours, states, rtol=0, atol=1e-8)
    # The outputs are the model's at each state.
    for x, y, t in zip(ours, outputs, times):
        np.testing.assert_allclose(rudy.ChaosPendulum.outputs(x, t, p), y, rtol=1e-14, atol=1e-15)


def test_specifieds_as_array_callable_and_dict():
    r = reference("pend10")
    constants = [plain(c) for c in r["constants"]]
    point = r["points"][0]
    x = floats(point["state"])
    p = dict(zip(constants, floats(point["constants"])))
    force = float(point["specifieds"][0])
    want = floats(point["rhs"])
    for spec in ([force], np.array([force]), lambda x, t: [force], {"F": force}, {"F": lambda x, t: force}):
        np.testing.assert_allclose(rudy.Pend10.rhs(x, 0.0, spec, p), want, rtol=1e-10, atol=1e-12)


def test_pydys_cython_rhs_agrees_at_random_states():
    """The chaos pendulum derived as the seed derives it (1.13), PyDy's
    Cython rhs generated, and compared with rudy's at random states."""
    pytest.importorskip("pydy")
    pytest.importorskip("Cython")
    from pydy.codegen.ode_function_generators import generate_ode_function
    from test_sympy_models import chaos_kane

    kane, [theta, phi], [omega, alpha], [mA, mB, lB, w, h, g] = chaos_kane()
    f = generate_ode_function(kane.forcing_full, [theta, phi], [omega, alpha], [mA, mB, lB, w, h, g],
                              mass_matrix=kane.mass_matrix_full, generator="cython")
    rng = np.random.default_rng(20261216)
    for _ in range(20):
        x = rng.uniform(-2, 2, 4)
        p = np.append(rng.uniform(0.05, 1.0, 5), 9.81)
        np.testing.assert_allclose(rudy.ChaosPendulum.rhs(x, 0.0, p), f(x, 0.0, p), rtol=1e-10, atol=1e-12)


def test_simulate_batch_equals_serial_runs_bit_for_bit():
    p, _, _, _ = chaos_reference_run()
    rng = np.random.default_rng(7)
    x0s = np.column_stack([rng.uniform(-1, 1, 1000), rng.uniform(-1, 1, 1000), np.zeros(1000), np.zeros(1000)])
    times = np.linspace(0.0, 2.0, 21)
    states, outputs = rudy.ChaosPendulum.simulate_batch(x0s, times, p)
    assert states.shape == (1000, 21, 4) and outputs.shape == (1000, 21, 3)
    for k in range(1000):
        s, o = rudy.ChaosPendulum.simulate(x0s[k], times, p)
        assert np.array_equal(states[k], s) and np.array_equal(outputs[k], o), k
    # One constant set per run.
    ps = np.tile([p[n] for n in rudy.ChaosPendulum.constants], (1000, 1))
    ps[:, 2] = rng.uniform(0.15, 0.3, 1000)
    states2, _ = rudy.ChaosPendulum.simulate_batch(x0s, times, ps)
    for k in (0, 499, 999):
        s, _ = rudy.ChaosPendulum.simulate(x0s[k], times, ps[k])
        assert np.array_equal(states2[k], s)


def test_bad_input_is_a_python_exception():
    p, x0, times, _ = chaos_reference_run()
    C = rudy.ChaosPendulum
    with pytest.raises(ValueError, match=r"x \(the state\) must have shape \(4,\)"):
        C.rhs([0.0, 0.0, 0.0], 0.0, p)
    with pytest.raises(ValueError, match=r"p \(the constants\) must have shape \(6,\)"):
        C.rhs(x0, 0.0, [1.0, 2.0])
    missing = dict(p)
    del missing["lB"]
    with pytest.raises(KeyError, match="constant `lB` is missing"):
        C.rhs(x0, 0.0, missing)
    with pytest.raises(KeyError, match="not a constant of the model"):
        C.rhs(x0, 0.0, dict(p, lC=1.0))
    with pytest.raises(ValueError, match="`phi` is NaN"):
        C.simulate([0.1, math.nan, 0.0, 0.0], times, p)
    with pytest.raises(ValueError, match=r"times must increase: times\[2\]"):
        C.simulate(x0, [0.0, 1.0, 0.5], p)
    with pytest.raises(ValueError, match="the model has specifieds"):
        rudy.Pend10.rhs(np.zeros(22), 0.0, None, dict.fromkeys(rudy.Pend10.constants, 1.0))
    with pytest.raises(ValueError, match="unknown method"):
        C.simulate(x0, times, p, method="euler")
    with pytest.raises(ValueError, match=r"x0s \(one initial state per row\)"):
        C.simulate_batch(np.zeros((3, 5)), times, p)
    with pytest.raises(rudy.SimulationError) as e:
        C.simulate(x0, times, p, max_steps=3)
    assert e.value.t is not None and 0.0 <= e.value.t <= times[-1]
    # A failing r(x, t) is raised as itself.
    with pytest.raises(ZeroDivisionError):
        rudy.Pend10.simulate(np.zeros(22), times, dict.fromkeys(rudy.Pend10.constants, 1.0), r=lambda x, t: 1 / 0)


def central_differences(f, x, h=1e-6):
    cols = []
    for k in range(len(x)):
        e = np.zeros(len(x))
        e[k] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.column_stack(cols)


def test_jacobian_and_linearization_against_finite_differences():
    p, _, _, _ = chaos_reference_run()
    x = np.array([0.3, -0.2, 0.5, 0.1])
    jac = rudy.ChaosPendulum.jacobian(x, 0.0, p)
    np.testing.assert_allclose(jac, central_differences(lambda y: rudy.ChaosPendulum.rhs(y, 0.0, p), x), rtol=1e-6, atol=1e-7)
    # pend10 hanging at rest: A = d rhs/dx, B = d rhs/dF.
    P = rudy.Pend10
    pp = {n: (9.81 if n == "g" else 1.0 if n.startswith("m") else 0.5) for n in P.constants}
    x0 = np.zeros(22)
    x0[1:11] = 0.05
    a, b = P.linearize(x0, [0.0], pp)
    np.testing.assert_allclose(a, central_differences(lambda y: P.rhs(y, 0.0, [0.0], pp), x0), rtol=1e-6, atol=1e-6)
    db = (P.rhs(x0, 0.0, [1e-6], pp) - P.rhs(x0, 0.0, [-1e-6], pp)) / 2e-6
    np.testing.assert_allclose(b[:, 0], db, rtol=1e-6, atol=1e-6)


def test_a_non_finite_constant_is_named_by_every_entry_point():
    p, x0, times, _ = chaos_reference_run()
    C = rudy.ChaosPendulum
    bad = dict(p, g=math.nan)
    for call in (
        lambda: C.rhs(x0, 0.0, bad),
        lambda: C.mass_matrix(x0, bad),
        lambda: C.forcing_full(x0, bad),
        lambda: C.jacobian(x0, 0.0, bad),
        lambda: C.linearize(x0, bad),
        lambda: C.simulate(x0, times, bad),
        lambda: C.simulate_batch(np.array([x0, x0]), times, [p, bad]),
    ):
        with pytest.raises(ValueError, match="the constant `g` is NaN"):
            call()
    with pytest.raises(ValueError, match="the constant `mB` is inf"):
        C.rhs(x0, 0.0, dict(p, mB=math.inf))


def test_rhs_names_the_speed_of_a_singular_mass_matrix():
    p, x0, _, _ = chaos_reference_run()
    # Massless plate and rod: nothing resists either speed.
    massless = dict(p, mA=0.0, mB=0.0)
    with pytest.raises(ValueError, match=r"at t = 0.5: the mass matrix is singular: no pivot for the speed") as e:
        rudy.ChaosPendulum.rhs(x0, 0.5, massless)
    assert e.value.t == 0.5
    assert e.value.quantity in rudy.ChaosPendulum.speeds


def test_a_constrained_run_checks_or_completes_its_initial_state():
    D = rudy.RollingDiscLagrange
    p = {"r": 0.3, "m": 2.0, "g": 9.81}
    names = D.states
    x0 = np.zeros(len(names))
    x0[names.index("q2")] = 0.2
    x0[names.index("w2")] = 8.0
    x0[names.index("z")] = 1.0  # off z = r cos(q2)
    times = np.linspace(0.0, 0.1, 5)
    with pytest.raises(rudy.SimulationError, match=r"off the constraint `z == r \* cos\(q2\)`.*complete=True") as e:
        D.simulate(x0, times, p)
    assert e.value.constraint == "z == r * cos(q2)"
    xs, _ = D.simulate(x0, times, p, complete=True)
    first = xs[0]
    # The closed forms of the contact: z = r cos(q2), so z' = -r sin(q2) q2'.
    assert first[names.index("z")] == pytest.approx(0.3 * math.cos(0.2), abs=1e-10)
    assert first[names.index("wz")] == pytest.approx(-0.3 * math.sin(0.2) * 8.0, abs=1e-10)
    assert first[names.index("q2")] == 0.2 and first[names.index("w2")] == 8.0
    with pytest.raises(rudy.SimulationError, match="off the constraint"):
        D.simulate_batch(np.array([x0]), times, [p])
    batch, _ = D.simulate_batch(np.array([x0]), times, [p], complete=True)
    np.testing.assert_array_equal(batch[0][0], first)
