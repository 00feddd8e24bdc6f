#!/usr/bin/env python3
"""Plots a 3D walk written by stride (chapter 4): DIR/trajectory.csv and DIR/summary.json.

Usage: /usr/bin/python3 tools/plot_stairs.py DIR

Writes
  DIR/com_height.png  the CoM height c^z and the support surface under it over the sampled
                      time (thesis figure 4.3), with the leg length ||c - p|| below;
  DIR/grf.png         the sum of the vertical contact forces (figure 4.4). When DIR's parent
                      holds runs of the same scenario family with and without compliance
                      (summary.json "slip" weight > 0 and = 0, same solver), both are drawn:
                      with compliance solid red, without dashed black.
"""

import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)


def read_run(directory):
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    columns = {}
    with open(os.path.join(directory, "trajectory.csv")) as f:
        for row in csv.DictReader(f):
            for key, value in row.items():
                columns.setdefault(key, []).append(float(value))
    return summary, columns


def compliance_pair(directory, summary):
    """The runs of DIR's parent with (slip weight > 0) and without compliance, same model, solver
    and footstep heights as DIR's run, as {True: dir, False: dir}; DIR itself included."""
    parent = os.path.dirname(os.path.abspath(directory))
    found = {}
    for name in sorted(os.listdir(parent)):
        candidate = os.path.join(parent, name)
        path = os.path.join(candidate, "summary.json")
        if not os.path.isfile(path) or not os.path.isfile(os.path.join(candidate, "trajectory.csv")):
            continue
        with open(path) as f:
            other = json.load(f)
        if other.get("footstep_heights_m") != summary.get("footstep_heights_m"):
            continue
        if other.get("solver") != summary.get("solver") or other.get("model") != summary.get("model"):
            continue
        compliant = other.get("slip", {}).get("weight", 0) > 0
        if os.path.samefile(candidate, directory) or compliant not in found:
            found[compliant] = candidate
    return found


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_stairs.py DIR")
    directory = sys.argv[1]
    summary, run = read_run(directory)
    t = run["t"]

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 5.5),
                                      gridspec_kw={"height_ratios": [2, 1]})
    top.plot(t, run["com_z"], "r-", label="CoM height $c^z$")
    top.plot(t, [z + summary["leg_length_m"] for z in run["foot_z"]], "k:", lw=1,
             label="support surface + $l_0$")
    top.set_ylabel("height [m]")
    top.legend(loc="lower right")
    top.set_title(f"{summary['scenario']}: CoM height ({summary['solver']}, {summary['integrator']})")
    bottom.plot(t, run["leg_length"], "b-")
    bottom.axhline(summary["leg_length_m"], color="k", ls=":", lw=1)
    bottom.set_ylabel("leg length [m]")
    bottom.set_xlabel("sampled time (single supports) [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "com_height.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4))
    pair = compliance_pair(directory, summary)
    styles = {True: ("r-", "with compliance"), False: ("k--", "without compliance")}
    if len(pair) == 2:
        for compliant in (False, True):
            other_summary, other = read_run(pair[compliant])
            style, label = styles[compliant]
            ax.plot(other["t"], other["grf_z"], style, label=f"{label} ({other_summary['scenario']})")
        ax.legend(loc="upper right")
    else:
        ax.plot(t, run["grf_z"], "r-")
    weight = summary["mass_kg"] * summary["gravity"]
    ax.axhline(weight, color="gray", ls=":", lw=1)
    ax.set_xlabel("sampled time (single supports) [s]")
    ax.set_ylabel("sum of vertical contact forces [N]")
    ax.set_title("vertical ground reaction force (dotted: body weight)")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "grf.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
