#!/usr/bin/env python3
"""Plots a benchmark run written by `stride bench`: DIR/results.json.

Usage: /usr/bin/python3 tools/plot_bench.py DIR

Writes DIR/<suite>.png for each suite: one horizontal bar per timed cell, its median time per
timed sample (log scale) with the p10-p90 range as an error bar, the suite's baseline cell
hatched and each bar labelled with its ratio to it; cells that were not solved are grey. And, if
the run has scaling sweeps, DIR/scaling.png: median time against size on log-log axes, one line
per sweep, labelled with its fitted slope.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def label(cell):
    parts = [cell["problem"], cell["solver"]]
    if cell["integrator"] != "-":
        parts.append(cell["integrator"])
    if cell["variant"] != "-":
        parts.append(cell["variant"])
    return " / ".join(parts)


def plot_suite(directory, suite, cells):
    timed = [c for c in cells if c["time_us"]["count"] > 0]
    fig, ax = plt.subplots(figsize=(9, 0.32 * max(len(timed), 3) + 1.4))
    for row, c in enumerate(timed):
        t = c["time_us"]
        colour = "tab:blue" if c["status"] == "solved" else "0.6"
        ax.barh(row, t["median"], color=colour, hatch="//" if c["id"] == c["baseline"] else None,
                edgecolor="black", linewidth=0.4)
        ax.errorbar(t["median"], row, xerr=[[t["median"] - t["p10"]], [t["p90"] - t["median"]]],
                    color="black", capsize=2, linewidth=0.8)
        if c["ratio"] is not None:
            ax.text(t["p90"] * 1.08, row, "%.3g×" % c["ratio"], va="center", fontsize=7)
    ax.set_yticks(range(len(timed)))
    ax.set_yticklabels([label(c) for c in timed], fontsize=7)
    ax.invert_yaxis()
    ax.set_xscale("log")
    unit = timed[0]["timed"] if timed else "sample"
    ax.set_xlabel("median thread CPU time per %s [µs], p10–p90 (ratio to the hatched baseline)" % unit)
    ax.set_title("stride bench: %s" % suite)
    ax.grid(axis="x", alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, suite + ".png"), dpi=120)
    plt.close(fig)


def plot_scaling(directory, fits):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for f in fits:
        name = "%s %s %s %s" % (f["suite"], f["solver"], f["integrator"], f["variant"])
        slope = "–" if f["slope"] is None else "%.2f" % f["slope"]
        ax.loglog(f["size"], f["median_us"], "o-", label="%s (%s; slope %s)" % (name.replace(" -", ""), f["sweep"], slope))
    ax.set_xlabel("size (nx: state size; N: horizon)")
    ax.set_ylabel("median time per sample or solve [µs]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "scaling.png"), dpi=120)
    plt.close(fig)


def main(directory):
    with open(os.path.join(directory, "results.json")) as f:
        results = json.load(f)
    suites = {}
    for cell in results["cells"]:
        suites.setdefault(cell["suite"], []).append(cell)
    for suite, cells in suites.items():
        plot_suite(directory, suite, cells)
    if results["scaling"]:
        plot_scaling(directory, results["scaling"])
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
