#!/usr/bin/env python3
"""The firmware's LQR gain (`K` in src/lib.rs), computed on the host.

A and B are the cart-pole's linearization at the upright point with the
firmware's constants (m0 = 1, m1 = 0.1, l0 = 0.5, g = 9.81), states
[q0, q1, u0, u1]: the closed form below, which `tests/host.rs` checks
`CartPole::linearize` against. Run with SciPy (for example the PyDy venv):

    target/venv-pydy/bin/python examples/firmware/lqr.py
"""
import numpy as np
from scipy.linalg import solve_continuous_are

g, m0, m1, l = 9.81, 1.0, 0.1, 0.5
A = np.array([[0, 0, 1, 0],
              [0, 0, 0, 1],
              [0, m1 * g / m0, 0, 0],
              [0, (m0 + m1) * g / (m0 * l), 0, 0]], float)
B = np.array([[0], [0], [1 / m0], [1 / (m0 * l)]], float)
Q = np.diag([10.0, 100.0, 1.0, 1.0])
R = np.array([[1.0]])
P = solve_continuous_are(A, B, Q, R)
K = np.linalg.solve(R, B.T @ P).ravel()
print("pub const K: [f64; 4] = [" + ", ".join(repr(float(k)) for k in K) + "];")
print("closed-loop eigenvalues:", np.linalg.eigvals(A - B @ K.reshape(1, 4)))
