#!/usr/bin/python3
"""tools/npz_to_qp.py (issue 18): the self-made QPs of tests/data/qp/npz, in the .npz form of the
qpsolvers benchmarks, convert to stride's QP files and `stride qp solve` finds their known optima
(objective to 1e-9 relative, KKT residuals at most 1e-9); malformed files are named, exit 2.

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
np.savez(os.path.join(bad, "no_q.npz"), P=np.eye(2))
np.savez(os.path.join(bad, "wrong_shape.npz"), P=np.eye(3), q=np.zeros(2))
np.savez(os.path.join(bad, "g_without_h.npz"), P=np.eye(2), q=np.zeros(2), G=np.ones((1, 2)), h=None)
for name, message in (("no_q", "P and q are required"), ("wrong_shape", "P is (3, 3), q has 2 entries"),
                      ("g_without_h", "G and h must be given together")):
    run = subprocess.run([sys.executable, tool, os.path.join(bad, name + ".npz"), npz[0], "--out", bad],
                         capture_output=True, text=True)
    check(run.returncode == 2, f"{name}: exit {run.returncode}, expected 2")
    check(name + ".npz" in run.stderr and message in run.stderr, f"{name}: message {run.stderr!r}")
    check(os.path.exists(os.path.join(bad, os.path.basename(npz[0])[:-4] + ".json")), f"{name}: the good file too")

print("npz_to_qp:", "FAILED" if failures else "passed", f"({len(expected)} QPs)")
sys.exit(1 if failures else 0)
