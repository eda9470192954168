"""Constraint forces and reactions from Python: the rolling disc's contact
force against SymPy 1.14's (``tests/reference/lagrange.json``, from
``tests/reference/make_lagrange.py``), the same force as the multipliers of
the disc by Lagrange's method, the bicycle's front normal force against
statics, and models without them."""

import json
import math
import os

import numpy as np
import pytest

import rudy

REFERENCE = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "reference", "lagrange.json")


def disc_reference():
    with open(REFERENCE) as f:
        return json.load(f)["rolling_disc_aux"]


def test_the_rolling_discs_contact_force_is_sympys():
    ref = disc_reference()
    p = {k: float(v) for k, v in ref["constants"].items()}
    assert rudy.RollingDisc.reaction_names == ["f1", "f2", "f3"]
    for state in ref["states"]:
        x = np.array(state["x"], dtype=float)
        np.testing.assert_allclose(rudy.RollingDisc.rhs(x, 0.0, p), np.array(state["xd"], dtype=float), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(rudy.RollingDisc.reactions(x, 0.0, p), np.array(state["reactions"], dtype=float), rtol=1e-12, atol=1e-12)


def test_multipliers_and_auxiliary_speeds_agree_on_the_rolling_disc():
    p = {"r": 0.3, "m": 2.0, "g": 9.81}
    rng = np.random.default_rng(23)
    for _ in range(5):
        x = rng.uniform(-1, 1, 6)
        qd = rudy.RollingDisc.rhs(x, 0.0, p)[:3]
        guess = np.concatenate([x[:3], [0.0, 0.0, p["r"] * math.cos(x[1])], qd, [0.0, 0.0, 0.0]])
        xl = rudy.RollingDiscLagrange.complete_state(guess, p)
        lam = rudy.RollingDiscLagrange.constraint_forces(xl, 0.0, p)
        f = rudy.RollingDisc.reactions(x, 0.0, p)
        c, s = math.cos(x[0]), math.sin(x[0])
        np.testing.assert_allclose(f, [-(lam[1] * c + lam[2] * s), -(-lam[1] * s + lam[2] * c), -lam[0]], rtol=1e-12, atol=1e-12)


def test_the_bicycles_front_wheel_carries_its_static_share():
    # Moore's parameters of the benchmark bicycle (examples/carvallo_whipple.rs).
    p = dict(rf=0.35, rr=0.3, d1=0.9534570696121849, d2=0.2676445084476887, d3=0.03207142672761929,
             l1=0.4707271515135145, l2=-0.47792881146460797, l3=-0.00597083392418685, l4=-0.3699518200282974,
             g=9.81, mc=85.0, md=2.0, me=4.0, mf=3.0, ic11=7.178169776497895, ic22=11.0, ic33=4.821830223502103,
             ic31=3.8225535938357873, id11=0.0603, id22=0.12, ie11=0.05841337700152972, ie22=0.06,
             ie33=0.007586622998470264, ie31=0.009119225261946298, if11=0.1405, if22=0.28)
    names = rudy.CarvalloWhipple.states
    guess = np.zeros(len(names))
    guess[names.index("q5")] = math.radians(18)
    guess[names.index("u6")] = -4.6 / p["rr"]
    x = rudy.CarvalloWhipple.complete_state(guess, [0.0, 0.0, 0.0], p)
    lam = rudy.CarvalloWhipple.constraint_forces(x, 0.0, [0.0, 0.0, 0.0], p)
    # Meijaard et al. 2007: g (85 * 0.3 + 4 * 0.9 + 3 * 1.02) / 1.02.
    assert lam[1] == pytest.approx(9.81 * (85 * 0.3 + 4 * 0.9 + 3 * 1.02) / 1.02, rel=1e-9)


def test_a_model_without_them_says_so():
    p = {"mA": 0.01, "mB": 0.1, "lB": 0.2, "w": 0.2, "h": 0.1, "g": 9.81}
    with pytest.raises(ValueError, match="no constraints"):
        rudy.ChaosPendulum.constraint_forces(np.zeros(4), 0.0, p)
    with pytest.raises(ValueError, match="no unknown forces"):
        rudy.ChaosPendulum.reactions(np.zeros(4), 0.0, p)
