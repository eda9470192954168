"""Events from Python: a model's declared events act in every run, and
``simulate(.., events=True)`` returns the event log; against the bouncing
ball's closed forms."""

import math

import numpy as np
import pytest

import rudy


def test_the_declared_floor_bounces_the_ball_as_the_closed_forms_say():
    h0, g, e = 1.0, 9.81, 0.8
    p = {"m": 0.2, "g": g, "e": e}
    assert rudy.BouncingBall.event_names == ["floor", "apex"]
    times = np.linspace(0.0, 10.0, 1001)
    states, outputs, log = rudy.BouncingBall.simulate(
        [h0, 0.0], times, p, method="dop853", rtol=1e-12, atol=1e-12, events=True
    )
    floors = [ev for ev in log if ev["name"] == "floor"]
    t1 = math.sqrt(2 * h0 / g)
    v1 = math.sqrt(2 * g * h0)
    t_k = t1
    for k, ev in enumerate(floors[:20]):
        assert ev["t"] == pytest.approx(t_k, abs=1e-9)
        rebound = e ** (k + 1) * v1
        assert ev["after"][1] == pytest.approx(rebound, abs=1e-9)
        assert ev["impulses"][0] == pytest.approx(0.2 * (ev["after"][1] - ev["before"][1]), abs=1e-9)
        t_k += 2 * rebound / g
    # The impacts accumulate: the run ends at rest, at t1 (1 + e) / (1 - e)
    # to within the time the last flights (below the default rest speed)
    # would take.
    last = log[-1]
    assert last["stopped"] and last["at_rest"] and last["name"] == "floor"
    assert last["t"] == pytest.approx(t1 * (1 + e) / (1 - e), abs=1e-6)
    # The arrays end at the rows the run reached.
    assert states.shape[0] == outputs.shape[0] and states.shape[0] < len(times)
    assert times[states.shape[0] - 1] <= last["t"]
    # Without events=True: the same run, two results.
    s2, o2 = rudy.BouncingBall.simulate([h0, 0.0], times, p, method="dop853", rtol=1e-12, atol=1e-12)
    assert np.array_equal(s2, states)


def test_a_bad_restitution_is_an_error_naming_the_event():
    with pytest.raises(Exception, match="the event `floor` at t = 0: the coefficient of restitution"):
        rudy.BouncingBall.simulate([1.0, 0.0], [0.0, 1.0], {"m": 1.0, "g": 9.81, "e": 1.5})
