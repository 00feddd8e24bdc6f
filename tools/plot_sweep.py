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
                        time of the runs at figures.trajectories.at, a panel per series value;
  DIR/energy.png        as figure 3.4 (sweeps with `multibody: true` and figures.energy): the
                        integral of squared joint torques (3.24) and of absolute joint power
                        (3.25) on the biped against the realised mean velocity, a marker per
                        value of figures.energy.series, only walks without unrealisable samples
                        that did not fall; dashed black lines at the velocity references;
  DIR/energy.md         the same as a table: per reference and series value, the realisable
                        walks, their mean (3.24) and (3.25), and the median over matched runs
                        (the same other parameters) of the ratio to figures.energy.baseline.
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


def realisable(run):
    return (run["status"] == "ok" and run["unrealisable_samples"] == 0 and run.get("torque_squared") is not None
            and run.get("joint_work_j") is not None)


def median(values):
    values = sorted(values)
    n = len(values)
    return float("nan") if n == 0 else (values[n // 2] if n % 2 else 0.5 * (values[n // 2 - 1] + values[n // 2]))


def plot_energy(directory, grid, runs, figure):
    energy = figure.get("energy", {})
    series_key = energy.get("series", "")
    if not series_key:
        return
    series = next(a["values"] for a in grid if a["key"] == series_key)
    # In the order of section_3_4.yaml: chapter 2 (black), without toes (green x), with (red +).
    styles = [("black", "."), ("tab:green", "x"), ("tab:red", "+"), ("tab:blue", "1")]
    fig, axes = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    references = sorted({float(r["parameters"][figure["velocity"]["x"]]) for r in runs}) if figure["velocity"]["x"] else []
    for ax, column, label in ((axes[0], "torque_squared", "(3.24) ∫ Σ τ² dt [N² m² s]"),
                              (axes[1], "joint_work_j", "(3.25) ∫ Σ |τ q̇| dt [J]")):
        for x in references:
            ax.axvline(x, linestyle="--", color="black", linewidth=0.6)
        for s, (colour, marker) in zip(series, itertools.cycle(styles)):
            mine = [r for r in runs if same(r["parameters"][series_key], s) and realisable(r)]
            ax.plot([r["mean_vx"] for r in mine], [r[column] for r in mine], marker, color=colour, linestyle="none",
                    markersize=5, label=f"{s} ({len(mine)} walks)")
        ax.set_ylabel(label)
        ax.grid(True, linewidth=0.3)
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("realised mean vx [m/s]")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "energy.png"), dpi=110)
    plt.close(fig)

    baseline = energy.get("baseline", "")
    x_key = figure["velocity"]["x"]
    others = [a["key"] for a in grid if a["key"] not in (series_key, x_key)]
    lines = ["| " + (x_key or "all") + " | " + " | ".join(
        f"{s}: walks, (3.24), (3.25)" + (f", ratio to {baseline}" if baseline and s != baseline else "")
        for s in series) + " |", "|---" * (len(series) + 1) + "|"]
    for x in (references or [None]):
        cells = []
        at_x = [r for r in runs if x is None or same(r["parameters"][x_key], str(x))]
        for s in series:
            mine = [r for r in at_x if same(r["parameters"][series_key], s) and realisable(r)]
            mean = lambda c: sum(r[c] for r in mine) / len(mine) if mine else float("nan")  # noqa: E731
            cell = f"{len(mine)}, {mean('torque_squared'):.4g}, {mean('joint_work_j'):.4g}"
            if baseline and s != baseline:
                ratios = {"torque_squared": [], "joint_work_j": []}
                for r in mine:
                    match = next((b for b in at_x if same(b["parameters"][series_key], baseline) and realisable(b)
                                  and all(same(b["parameters"][k], r["parameters"][k]) for k in others)), None)
                    if match:
                        for c in ratios:
                            ratios[c].append(r[c] / match[c])
                cell += (f", {median(ratios['torque_squared']):.3f} / {median(ratios['joint_work_j']):.3f}"
                         f" ({len(ratios['torque_squared'])} pairs)")
            cells.append(cell)
        lines.append(f"| {x if x is not None else 'all'} | " + " | ".join(cells) + " |")
    with open(os.path.join(directory, "energy.md"), "w", encoding="utf-8") as f:
        f.write("Figure 3.4's criteria on the biped (multibody truth), realisable walks only; ratios are medians over"
                " matched runs, (3.24) / (3.25).\n\n" + "\n".join(lines) + "\n")


def main(argv):
    if len(argv) != 2:
        print("usage: plot_sweep.py DIR", file=sys.stderr)
        return 2
    try:
        _, grid, runs, figure = load(argv[1])
        plot_velocity(argv[1], grid, runs, figure)
        plot_trajectories(argv[1], grid, runs, figure)
        plot_energy(argv[1], grid, runs, figure)
    except InputError as e:
        print(f"plot_sweep.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
