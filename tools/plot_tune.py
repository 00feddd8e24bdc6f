#!/usr/bin/env python3
"""Plots a tuning written by `stride tune`: DIR/tuning.csv.

Usage: /usr/bin/python3 tools/plot_tune.py DIR

Writes DIR/convergence.png: each walk's score (dots; failed walks, with a `failure`, left out)
and the best so far among those (line) against the evaluation, the baseline (the scenario as
given) dashed.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(directory):
    with open(os.path.join(directory, "tuning.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("plot_tune: tuning.csv has no rows", file=sys.stderr)
        return 1
    scores = [float(r["score"]) if r["score"] not in ("", "null") else float("nan") for r in rows]
    failed = [bool(r["failure"]) for r in rows]
    best, running = [], float("inf")
    for s, f in zip(scores, failed):
        if not f:
            running = min(running, s)
        best.append(running)
    ok = [(i, s) for i, (s, f) in enumerate(zip(scores, failed)) if not f]
    fig, ax = plt.subplots(figsize=(7, 4))
    if ok:
        ax.plot([i for i, _ in ok], [s for _, s in ok], "o", color="tab:blue", label="walk")
    ax.plot(range(len(best)), best, "-", color="tab:red", label="best so far")
    if not failed[0]:
        ax.axhline(scores[0], color="black", linestyle="--", label="as given")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("score (lower is better)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "convergence.png"), dpi=120)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
