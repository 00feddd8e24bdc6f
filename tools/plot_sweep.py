#!/usr/bin/env python3
"""Plots a sweep written by `stride sweep`: DIR/results.json and DIR/runs/run_NNNN.csv.

Usage: /usr/bin/python3 tools/plot_sweep.py DIR

Writes
  DIR/velocity.png      as thesis figure 3.5: the realised mean velocity (the two-step mean of the
                        walking segment) against the reference, a line per value of the sweep's
                        figures.velocity.series, a panel per combination of the other axes; a
                        filled dot is a realisable walk, an x one with samples the biped cannot
                        take, a triangle a fall; runs that stopped with an error are left out;
                        the dashed green line is the reference;
  DIR/trajectories.png  as figure 3.6: CoM (red), CoP (black) and feet (dashed) along x over
                        time of the runs at figures.trajectories.at, a panel per series value.
"""

import csv
import itertools
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)


class InputError(Exception):
    """The input files are missing or malformed."""


def same(a, b):
    """Grid values are YAML texts: equal as texts or as numbers (0.8 = 0.80)."""
    if a == b:
        return True
    try:
        return float(a) == float(b)
    except ValueError:
        return False


def load(directory):
    path = os.path.join(directory, "results.json")
    try:
        with open(path, encoding="utf-8") as f:
            results = json.load(f)
        return results, results["grid"], results["runs"], results["figures"]
    except (OSError, ValueError, KeyError) as e:
        raise InputError(f"{path}: {e}") from e


def plot_velocity(directory, grid, runs, figure):
    x_key, series_key = figure["velocity"]["x"], figure["velocity"]["series"]
    if not x_key or not series_key:
        raise InputError("results.json: figures.velocity needs x and series")
    others = [a for a in grid if a["key"] not in (x_key, series_key)]
    combos = list(itertools.product(*[a["values"] for a in others])) or [()]
    series = next(a["values"] for a in grid if a["key"] == series_key)
    if len(others) == 2:
        rows, cols = len(others[0]["values"]), len(others[1]["values"])
    else:
        cols = min(4, len(combos))
        rows = (len(combos) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows), squeeze=False, sharex=True, sharey=True)
    colours = ["tab:blue", "tab:orange", "tab:red", "tab:green", "tab:purple", "tab:brown"]
    for i, combo in enumerate(combos):
        ax = axes[i // cols][i % cols]
        chosen = [r for r in runs if all(same(r["parameters"][a["key"]], v) for a, v in zip(others, combo))]
        xs_all = sorted({float(r["parameters"][x_key]) for r in chosen})
        if xs_all:
            ax.plot(xs_all, xs_all, "--", color="tab:green", linewidth=1)
        for s, colour in zip(series, itertools.cycle(colours)):
            mine = sorted((r for r in chosen if same(r["parameters"][series_key], s) and r["status"] != "error"),
                          key=lambda r: float(r["parameters"][x_key]))
            if not mine:
                continue
            xs = [float(r["parameters"][x_key]) for r in mine]
            ys = [r["mean_vx"] if r["mean_vx"] is not None else float("nan") for r in mine]
            ax.plot(xs, ys, "-", color=colour, linewidth=1, label=s)
            for x, y, r in zip(xs, ys, mine):
                marker = "v" if r["status"] == "fell" else ("x" if r["unrealisable_samples"] > 0 else "o")
                ax.plot([x], [y], marker, color=colour, markersize=4)
        ax.set_title(", ".join(f"{a['key']} = {v}" for a, v in zip(others, combo)), fontsize=7)
        ax.grid(True, linewidth=0.3)
    for j in range(len(combos), rows * cols):
        axes[j // cols][j % cols].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel(f"{x_key} [m/s]")
    for row in axes:
        row[0].set_ylabel("realised mean vx [m/s]")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=len(series), fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(os.path.join(directory, "velocity.png"), dpi=110)
    plt.close(fig)


def read_run(directory, index):
    path = os.path.join(directory, "runs", f"run_{index:04d}.csv")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
        return {k: [float(r[k]) for r in rows] for k in ("t", "com_x", "cop_x", "foot_l_x", "foot_r_x")}
    except (OSError, KeyError, ValueError) as e:
        raise InputError(f"{path}: {e}") from e


def plot_trajectories(directory, grid, runs, figure):
    series_key, at = figure["trajectories"]["series"], figure["trajectories"]["at"]
    if not series_key:
        raise InputError("results.json: figures.trajectories needs series")
    series = next(a["values"] for a in grid if a["key"] == series_key)
    fig, axes = plt.subplots(len(series), 1, figsize=(9, 2.4 * len(series)), squeeze=False, sharex=True)
    for ax, s in zip(axes[:, 0], series):
        run = next((r for r in runs if same(r["parameters"][series_key], s)
                    and all(same(r["parameters"][k], v) for k, v in at.items())), None)
        ax.set_title(f"{series_key} = {s}" + (f" ({run['status']}, {run['unrealisable_samples']} unrealisable samples)"
                                               if run else " (no run)"), fontsize=8)
        if run is None or run["status"] == "error":
            continue
        d = read_run(directory, run["run"])
        ax.plot(d["t"], d["foot_l_x"], "--", color="black", linewidth=0.8, label="feet")
        ax.plot(d["t"], d["foot_r_x"], "--", color="grey", linewidth=0.8)
        ax.plot(d["t"], d["cop_x"], "-", color="black", linewidth=1, label="CoP")
        ax.plot(d["t"], d["com_x"], "-", color="red", linewidth=1.2, label="CoM")
        ax.set_ylabel("x [m]")
        ax.grid(True, linewidth=0.3)
    axes[0][0].legend(fontsize=7, loc="upper left")
    axes[-1][0].set_xlabel("t [s]")
    fig.suptitle(", ".join(f"{k} = {v}" for k, v in at.items()), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "trajectories.png"), dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print("usage: plot_sweep.py DIR", file=sys.stderr)
        return 2
    try:
        _, grid, runs, figure = load(argv[1])
        plot_velocity(argv[1], grid, runs, figure)
        plot_trajectories(argv[1], grid, runs, figure)
    except InputError as e:
        print(f"plot_sweep.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
