#!/usr/bin/python3
"""tools/npz_to_qp.py (issue 18): the self-made QPs of tests/data/qp/npz, in the .npz form of the
qpsolvers benchmarks, convert to stride's QP files and `stride qp solve` finds their known optima
(objective to 1e-9 relative, KKT residuals at most 1e-9: the QPs are strictly convex, so that is
their unique optimum x*); malformed files — wrong shapes, NaN, infinite or infeasible bounds,
colliding names — are named, exit 2, and the good files of the same call still converted.

    tools_npz_to_qp.py STRIDE SOURCE_DIR WORK_DIR
"""
import csv
import json
import os
import subprocess
import sys

import numpy as np

stride, source, work = sys.argv[1:4]
tool = os.path.join(source, "tools", "npz_to_qp.py")
data = os.path.join(source, "tests", "data", "qp", "npz")
expected = json.load(open(os.path.join(data, "expected.json")))
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAILED:", what)


npz = sorted(os.path.join(data, f) for f in os.listdir(data) if f.endswith(".npz"))
check(len(npz) == len(expected) >= 4, f"{len(npz)} .npz files for {len(expected)} expected solutions")
converted = os.path.join(work, "converted")
run = subprocess.run([sys.executable, tool, *npz, "--out", converted], capture_output=True, text=True)
check(run.returncode == 0, f"converting: exit {run.returncode}: {run.stderr}")
files = [os.path.join(converted, os.path.basename(f)[:-4] + ".json") for f in npz]
run = subprocess.run([stride, "qp", "solve", *files, "--out", os.path.join(work, "solved")], capture_output=True, text=True)
check(run.returncode == 0, f"stride qp solve: exit {run.returncode}: {run.stderr}")
rows = {r["name"]: r for r in csv.DictReader(open(os.path.join(work, "solved", "qp_results.csv")))}
for name, known in expected.items():
    row = rows.get(name)
    check(row is not None, f"{name}: no result row")
    if row is None:
        continue
    check(row["status"] == "solved", f"{name}: status {row['status']}")
    objective = float(row["objective"])
    check(abs(objective - known["objective"]) <= 1e-9 * (1 + abs(known["objective"])),
          f"{name}: objective {objective}, known {known['objective']}")
    for column in ("primal_residual", "dual_residual", "complementarity"):
        check(float(row[column]) <= 1e-9, f"{name}: {column} {row[column]}")

# Malformed files: named, exit 2, the good ones still converted.
bad = os.path.join(work, "bad")
os.makedirs(bad, exist_ok=True)
G = np.ones((3, 2))
cases = {
    "no_q": ({"P": np.eye(2)}, "P and q are required"),
    "wrong_shape": ({"P": np.eye(3), "q": np.zeros(2)}, "P is (3, 3), q has 2 entries"),
    "g_without_h": ({"P": np.eye(2), "q": np.zeros(2), "G": G, "h": None}, "G and h must be given together"),
    "g_transposed": ({"P": np.eye(3), "q": np.zeros(3), "G": G, "h": np.zeros(2)}, "G is (3, 2), needs (2, 3)"),
    "infinite_b": ({"P": np.eye(2), "q": np.zeros(2), "A": np.ones((1, 2)), "b": np.array([np.inf])},
                   "an infinite right-hand side"),
    "h_minus_inf": ({"P": np.eye(2), "q": np.zeros(2), "G": np.ones((1, 2)), "h": np.array([-np.inf])},
                    "leaves no feasible x"),
    "nan_q": ({"P": np.eye(2), "q": np.array([0.0, np.nan])}, "q: contains NaN"),
}
good = os.path.join(bad, os.path.basename(npz[0])[:-4] + ".json")
for name, (parts, message) in cases.items():
    np.savez(os.path.join(bad, name + ".npz"), **parts)
    if os.path.exists(good):
        os.remove(good)
    run = subprocess.run([sys.executable, tool, os.path.join(bad, name + ".npz"), npz[0], "--out", bad],
                         capture_output=True, text=True)
    check(run.returncode == 2, f"{name}: exit {run.returncode}, expected 2 ({run.stderr.strip()})")
    check(name + ".npz" in run.stderr and message in run.stderr, f"{name}: message {run.stderr!r}")
    check(os.path.exists(good), f"{name}: the good file is converted too")
# Two inputs of the same name would overwrite each other.
other = os.path.join(bad, "again")
os.makedirs(other, exist_ok=True)
twin = os.path.join(other, os.path.basename(npz[0]))
with open(npz[0], "rb") as f, open(twin, "wb") as g:
    g.write(f.read())
run = subprocess.run([sys.executable, tool, npz[0], twin, "--out", bad], capture_output=True, text=True)
check(run.returncode == 2 and "the outputs would collide" in run.stderr, f"same names: {run.returncode} {run.stderr!r}")

print("npz_to_qp:", "FAILED" if failures else "passed", f"({len(expected)} QPs)")
sys.exit(1 if failures else 0)
