#!/usr/bin/python3
"""Writes the self-made QPs of this folder in the .npz form of the qpsolvers benchmarks (keys P,
q, G, h, A, b, lb, ub; absent parts None) and expected.json, their solutions. Each optimum is
known by construction (KKT conditions chosen first), not by a solver:

  box_diagonal        diagonal P, bounds only: x* = clip(-q / diag(P), lb, ub)
  equality            dense P, A x = b only: x* from the KKT system [P Aᵀ; A 0]
  inequality_active   G x ≤ h with two rows active at a chosen x* (multipliers 1.5, 0.7), q = −P x* − Gᵀμ
  mixed_with_none     the last with an equality and bounds, G and lb stored as None where absent

Run from anywhere: /usr/bin/python3 tests/data/qp/npz/make_set.py (rewrites the files).
"""
import json
import os

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
rng = np.random.default_rng(17)
expected = {}


def spd(n):
    M = rng.normal(size=(n, n))
    return M @ M.T + n * np.eye(n)


def save(name, x, **parts):
    path = os.path.join(here, name + ".npz")
    np.savez(path, **parts)
    P, q = parts["P"], parts["q"]
    expected[name] = {"x": x.tolist(), "objective": float(0.5 * x @ P @ x + q @ x)}


# box_diagonal
d = np.array([2.0, 1.0, 4.0, 0.5])
q = np.array([-4.0, 3.0, -1.0, -2.0])
lb, ub = np.array([-1.0, -1.0, -1.0, 0.0]), np.array([1.0, 1.0, 1.0, 10.0])
save("box_diagonal", np.clip(-q / d, lb, ub), P=np.diag(d), q=q, G=None, h=None, A=None, b=None, lb=lb, ub=ub)

# equality
n, m = 5, 2
P, q, A, b = spd(n), rng.normal(size=n), rng.normal(size=(m, n)), rng.normal(size=m)
K = np.block([[P, A.T], [A, np.zeros((m, m))]])
x = np.linalg.solve(K, np.concatenate([-q, b]))[:n]
save("equality", x, P=P, q=q, G=None, h=None, A=A, b=b, lb=None, ub=None)

# inequality_active
n = 4
P, G, x = spd(n), rng.normal(size=(3, n)), rng.normal(size=n)
mu = np.array([1.5, 0.7, 0.0])
h = G @ x + np.array([0.0, 0.0, 0.4])  # rows 0, 1 active, row 2 inactive
q = -P @ x - G.T @ mu
save("inequality_active", x, P=P, q=q, G=G, h=h, A=None, b=None, lb=None, ub=None)

# mixed_with_none: an equality through x*, an upper bound active at x*[0] with multiplier 0.9
n = 4
P, x = spd(n), np.array([0.5, -0.2, 0.3, 0.1])
A = rng.normal(size=(1, n))
b = A @ x
nu, lam = 0.9, -0.4  # bound multiplier (≥ 0) and the equality's (any sign)
ub = np.array([0.5, 10.0, 10.0, 10.0])
q = -P @ x - A.T @ np.array([lam]) - nu * np.eye(n)[0]
save("mixed_with_none", x, P=P, q=q, G=None, h=None, A=A, b=b, lb=None, ub=ub)

with open(os.path.join(here, "expected.json"), "w") as f:
    json.dump(expected, f, indent=2)
    f.write("\n")
print("wrote", ", ".join(sorted(expected)))
