#!/usr/bin/python3
"""`stride bench --quick` (issue 18): the run writes results.json, results.md and a PNG per suite,
and what they say holds up:
  - results.json reads as format stride-bench-results 1, with the machine, CPU, compiler, flags,
    stride's version and commit, the date and the command;
  - every selected suite has cells, none could not be measured (status error), and every cell's
    times are ordered (p10 <= median <= p90 <= max) with its ratio to a baseline cell of the
    same suite, whose own ratio is 1;
  - qp: every solve meets its KKT conditions (relative residuals <= 1e-8), warm starts take
    fewer iterations than cold solves;
  - ocp: each solver's objective agrees with Ipopt's on the same problem and integrator
    (1e-6 relative) wherever both solved;
  - nmpc: where allocations are counted (the release tool), an RTI sample allocates nothing;
  - scaling: the nx and N sweeps are fitted, with finite slopes;
  - results.md has a table per suite and the fits; `stride bench compare` of the run with
    itself finds no change and exits 0; a malformed results.json is named and exits 1; an
    unknown suite or a pattern matching nothing exits 2.

    bench_quick.py STRIDE SOURCE_DIR WORK_DIR SUITE[,SUITE...] counted|uncounted

The qp suite also solves two QP files of tests/data/qp (--qp): a cold cell each and their
sequence warm.

`counted`: the tool counts allocations (a release build), so a cold QP solve (a solver constructed)
must show some and an RTI sample none; `uncounted` (a sanitizer build): every count is null.
"""
import json
import math
import os
import subprocess
import sys

stride, source, work, suites, counting = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4].split(","), sys.argv[5]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAILED:", what)


out = os.path.join(work, "run")
qp_files = [os.path.join(source, "tests", "data", "qp", f) for f in ("box_2d.json", "box_2d_shifted.json")]
run = subprocess.run([stride, "bench", "--suite", ",".join(suites), "--quick", "--out", out] +
                     (["--qp", *qp_files] if "qp" in suites else []), capture_output=True, text=True)
print(run.stdout)
check(run.returncode == 0, f"stride bench: exit {run.returncode}: {run.stderr[-3000:]}")
results = json.load(open(os.path.join(out, "results.json")))
check(results["format"] == "stride-bench-results" and results["version"] == 1, "format and version")
env = results["environment"]
for path in (("machine", "cpu"), ("machine", "cores"), ("compiler",), ("flags",), ("stride", "version"),
             ("stride", "commit"), ("date",), ("command",)):
    value = env
    for key in path:
        value = value.get(key) if isinstance(value, dict) else None
    check(value not in (None, "", []), "environment." + ".".join(path) + " is recorded")

cells = results["cells"]
by_id = {c["id"]: c for c in cells}
check(sorted({c["suite"] for c in cells}) == sorted(suites), f"suites {sorted({c['suite'] for c in cells})}")
for c in cells:
    check(c["status"] in ("solved", "failed", "skipped"), f"{c['id']}: status {c['status']}: {c['message']}")
    check(c["id"] == "/".join([c["suite"], c["problem"], c["solver"], c["integrator"], c["variant"]]), c["id"] + ": id")
    t = c["time_us"]
    if c["status"] == "solved":
        check(t["count"] > 0 and 0 <= t["p10"] <= t["median"] <= t["p90"] <= t["p99"] <= t["p99_9"] <= t["max"], f"{c['id']}: times {t}")
        check(c["ratio"] is not None and c["ratio"] >= 0, f"{c['id']}: ratio {c['ratio']}")
    if counting == "uncounted":
        check(c["allocations"] is None, f"{c['id']}: allocations counted in a build that cannot count")
    base = by_id.get(c["baseline"])
    check(base is not None and base["suite"] == c["suite"], f"{c['id']}: baseline {c['baseline']} ran")
    if c["id"] == c["baseline"]:
        check(c["ratio"] == 1.0, f"{c['id']}: the baseline's ratio is {c['ratio']}")
    if c["solver"] == "nlopt" and c["status"] == "skipped":
        check("variables" in c["message"], f"{c['id']}: why skipped: {c['message']}")

if "qp" in suites:
    for c in (c for c in cells if c["suite"] == "qp"):
        kkt = c["kkt"]
        check(c["status"] == "solved" and None not in kkt.values() and max(kkt.values()) <= 1e-8, f"{c['id']}: KKT {kkt}")
        if counting == "counted" and c["variant"] == "cold":
            check(c["allocations"] is not None and c["allocations"] > 0, f"{c['id']}: constructing a solver allocates")
        cold = by_id.get(c["id"][: -len("warm")] + "cold")
        if c["variant"] == "warm" and cold:
            check(c["iterations"] < cold["iterations"], f"{c['id']}: {c['iterations']} iterations, cold {cold['iterations']}")
    for name in ("qp/box_2d/dense_qp/-/cold", "qp/box_2d_shifted/dense_qp/-/cold", "qp/qp_files/dense_qp/-/warm"):
        check(by_id.get(name, {}).get("status") == "solved", f"{name}: the --qp files' cells solved")

if "ocp" in suites:
    for c in (c for c in cells if c["suite"] == "ocp" and c["solver"] == "ipopt" and c["integrator"] == "erk"):
        check(c["status"] == "solved", f"{c['id']}: Ipopt, the reference, solved: {c['message']}")
    for c in (c for c in cells if c["suite"] == "ocp" and c["status"] == "solved" and c["solver"] != "ipopt"):
        ipopt = by_id.get("/".join(["ocp", c["problem"], "ipopt", c["integrator"], "-"]))
        if ipopt and ipopt["status"] == "solved":
            gap = abs(c["objective"] - ipopt["objective"]) / max(1.0, abs(ipopt["objective"]))
            check(gap <= 1e-6, f"{c['id']}: objective {c['objective']} vs Ipopt's {ipopt['objective']}")
    check(any(c["solver"] == "nlopt" and c["status"] == "solved" for c in cells if c["suite"] == "ocp"),
          "ocp: NLopt solved some problem")

if "nmpc" in suites:
    for c in (c for c in cells if c["suite"] == "nmpc" and c["solver"] == "rti" and "stairs" not in c["problem"]):
        if counting == "counted":
            check(c["allocations"] == 0, f"{c['id']}: {c['allocations']} allocations per sample")
    for c in (c for c in cells if c["suite"] == "nmpc" and c["solver"] == "rti" and c["status"] == "solved"):
        check(c["preparation_us"]["count"] > 0 or "stairs" in c["problem"], f"{c['id']}: preparation/feedback split")

sweeps = {f["sweep"] for f in results["scaling"]}
for f in results["scaling"]:
    check(f["slope"] is not None and math.isfinite(f["slope"]) and len(f["size"]) >= 3, f"scaling fit {f}")
if "nmpc" in suites:
    check({"nx", "N"} <= sweeps, f"nmpc sweeps fitted: {sweeps}")

md = open(os.path.join(out, "results.md")).read()
for s in suites:
    check(f"\n## {s}\n" in md, f"results.md has a {s} table")
    png = os.path.join(out, s + ".png")
    check(os.path.isfile(png) and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is a PNG")
if results["scaling"]:
    check("## Scaling" in md and os.path.isfile(os.path.join(out, "scaling.png")), "scaling table and plot")

json_file = os.path.join(out, "results.json")
run = subprocess.run([stride, "bench", "compare", json_file, json_file], capture_output=True, text=True)
check(run.returncode == 0 and "0 slower, 0 faster, 0 with another status" in run.stdout,
      f"compare with itself: exit {run.returncode}: {run.stdout[:400]} {run.stderr}")
broken = os.path.join(work, "broken.json")
document = json.load(open(json_file))
del document["cells"][0]["time_us"]
json.dump(document, open(broken, "w"))
run = subprocess.run([stride, "bench", "compare", json_file, broken], capture_output=True, text=True)
check(run.returncode == 1 and "broken.json: cells[0].time_us is missing" in run.stderr,
      f"malformed results: exit {run.returncode}: {run.stderr}")
run = subprocess.run([stride, "bench", "--suite", "qpp", "--out", os.path.join(work, "x")], capture_output=True, text=True)
check(run.returncode == 2 and "--suite 'qpp' is not one of" in run.stderr, f"unknown suite: exit {run.returncode}: {run.stderr}")
run = subprocess.run([stride, "bench", "--suite", "qp", "--problems", "nothing*", "--out", os.path.join(work, "x")],
                     capture_output=True, text=True)
check(run.returncode == 2 and "--problems 'nothing*' matches none" in run.stderr,
      f"pattern matching nothing: exit {run.returncode}: {run.stderr}")

print(f"{len(cells)} cells checked; {len(failures)} failures")
sys.exit(1 if failures else 0)
