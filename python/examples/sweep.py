"""Parameter sweeps on a Dask cluster, each task a chunk of runs through
``simulate_batch`` on a worker (all of its cores, the GIL released).

* The seed's chaos study (1.13.10): the chaos pendulum from a grid of
  initial angles; how far apart the plate's angles end after 10 s shows
  the sensitivity to initial conditions.
* The bicycle (1.12) over forward speed and its rider's mass: the lean
  after 5 s from a small roll rate, decaying in the benchmark's self-stable
  speed range and growing outside it.

The same code runs on a LocalCluster and on a real scheduler: workers need
only the rudy wheel (and numpy).

    python sweep.py                      # a LocalCluster on this machine
    python sweep.py tcp://scheduler:8786 # a running cluster
"""

import sys

import numpy as np

import rudy

# The benchmark bicycle (Meijaard et al. 2007), in rudy's constant names.
BICYCLE = dict(
    rf=0.35, rr=0.3, d1=0.9534570696121849, d2=0.2676445084476887, d3=0.03207142672761929,
    l1=0.4707271515135145, l2=-0.47792881146460797, l3=-0.00597083392418685, l4=-0.3699518200282974,
    g=9.81, mc=85.0, md=2.0, me=4.0, mf=3.0, ic11=7.178169776497895, ic22=11.0, ic33=4.821830223502103,
    ic31=3.8225535938357873, id11=0.0603, id22=0.12, ie11=0.05841337700152972, ie22=0.06,
    ie33=0.007586622998470264, ie31=0.009119225261946298, if11=0.1405, if22=0.28,
)

CHAOS = dict(mA=0.01, mB=0.1, lB=0.2, w=0.2, h=0.1, g=9.81)


def run_chunk(model, x0s, times, ps, r=None, options=None):
    """One task: ``simulate_batch`` of ``rudy.<model>`` on the worker."""
    return getattr(rudy, model).simulate_batch(x0s, times, ps, r, **(options or {}))


def sweep(client, model, x0s, times, ps, r=None, chunk=250, **options):
    """``simulate_batch`` over chunks of runs on ``client``'s workers, the
    results stacked in run order (equal to one serial ``simulate_batch``)."""
    ps = np.asarray([[p[n] for n in getattr(rudy, model).constants] for p in ps]) if isinstance(ps, list) else ps
    futures = [
        client.submit(run_chunk, model, x0s[k:k + chunk], times, ps[k:k + chunk], r, options, pure=False)
        for k in range(0, len(x0s), chunk)
    ]
    parts = client.gather(futures)
    return np.concatenate([s for s, _ in parts]), np.concatenate([o for _, o in parts])


def chaos_grid(n):
    """x0s and ps of the seed's study: theta about 45 degrees and phi about
    0.5 degrees, perturbed on an n x n grid."""
    theta = np.radians(45.0) + np.linspace(-0.01, 0.01, n)
    phi = np.radians(0.5) + np.linspace(-0.01, 0.01, n)
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    x0s = np.column_stack([th.ravel(), ph.ravel(), np.zeros(n * n), np.zeros(n * n)])
    p = np.array([CHAOS[k] for k in rudy.ChaosPendulum.constants])
    return x0s, np.tile(p, (n * n, 1))


def bicycle_grid(speeds, rider_masses):
    """Upright at each forward speed with a 0.5 rad/s roll rate, for each
    rider mass: x0s completed on the constraints, and their ps."""
    x0s, ps = [], []
    names = rudy.CarvalloWhipple.constants
    for v in speeds:
        for mc in rider_masses:
            p = dict(BICYCLE, mc=mc)
            guess = [0.0, 0.0, 1e-8, 0.3, 0.5, -v / p["rr"], 0.0, 0.0, 0.0, 0.0]
            x0s.append(rudy.CarvalloWhipple.complete_state(guess, [0.0, 0.0, 0.0], p))
            ps.append([p[k] for k in names])
    return np.array(x0s), np.array(ps)


def main(address=None):
    from dask.distributed import Client, LocalCluster

    cluster = None if address else LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                                                dashboard_address=None)
    with Client(address or cluster) as client:
        x0s, ps = chaos_grid(40)
        times = np.linspace(0.0, 10.0, 101)
        states, _ = sweep(client, "ChaosPendulum", x0s, times, ps)
        spread = np.degrees(states[:, -1, 1].max() - states[:, -1, 1].min())
        print(f"chaos: {len(x0s)} runs; initial angles within 0.02 rad end {spread:.1f} degrees apart in phi")

        speeds = np.linspace(4.0, 8.0, 9)
        masses = [70.0, 85.0, 100.0]
        x0s, ps = bicycle_grid(speeds, masses)
        times = np.linspace(0.0, 3.0, 31)
        states, _ = sweep(client, "CarvalloWhipple", x0s, times, ps, r=[0.0, 0.0, 0.0], chunk=8, method="dop853")
        lean = np.abs(states[:, -1, 1]).reshape(len(speeds), len(masses))
        print("bicycle: |lean| after 3 s (rad) by speed (rows) and rider mass (kg)", masses)
        for v, row in zip(speeds, lean):
            print(f"  {v:4.1f} m/s  " + "  ".join(f"{x:9.2e}" for x in row))
    if cluster is not None:
        cluster.close()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
