"""The Dask sweep (examples/sweep.py) on a LocalCluster of two worker
processes on 127.0.0.1 equals the serial sweep bit for bit."""

import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "examples"))

import rudy  # noqa: E402
import sweep  # noqa: E402


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                                       dashboard_address=None, processes=True)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def test_chaos_sweep_on_a_cluster_equals_the_serial_sweep(client):
    x0s, ps = sweep.chaos_grid(12)
    times = np.linspace(0.0, 5.0, 51)
    states, outputs = sweep.sweep(client, "ChaosPendulum", x0s, times, ps, chunk=25)
    serial, serial_outputs = rudy.ChaosPendulum.simulate_batch(x0s, times, ps)
    assert states.shape == (144, 51, 4)
    assert np.array_equal(states, serial) and np.array_equal(outputs, serial_outputs)


def test_bicycle_sweep_on_a_cluster_equals_the_serial_sweep(client):
    x0s, ps = sweep.bicycle_grid([3.0, 5.0, 7.0], [70.0, 85.0])
    times = np.linspace(0.0, 2.0, 21)
    states, _ = sweep.sweep(client, "CarvalloWhipple", x0s, times, ps, r=[0.0, 0.0, 0.0], chunk=2)
    serial, _ = rudy.CarvalloWhipple.simulate_batch(x0s, times, ps, [0.0, 0.0, 0.0])
    assert np.array_equal(states, serial)
    # Inside the benchmark's self-stable speed range (about 4.3 to 6.0 m/s)
    # the lean decays; at 3 m/s it grows.
    lean = np.abs(states[:, -1, 1])
    assert lean[2] < lean[0] and lean[3] < lean[1]
