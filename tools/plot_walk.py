#!/usr/bin/env python3
"""Plots a closed-loop walk written by stride: DIR/trajectory.csv and DIR/summary.json.

Usage: /usr/bin/python3 tools/plot_walk.py DIR

Writes
  DIR/top_view.png  footprints (the sole as a rotated rectangle at every landing position,
                    with the CoP-admissible area shrunk by the margin, (2.57)), CoP (black) and
                    CoM (red) paths, as the left of thesis figure 2.2;
  DIR/velocity.png  forward and lateral CoM velocity, its mean over two steps (the quantity of
                    (2.29), from positions: (c(t) - c(t - 2 T_s)) / (2 T_s)) and the reference.
"""

import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

NUMERIC_COLUMNS = [
    "t", "com_x", "com_y", "com_z", "com_vx", "com_vy", "com_ax", "com_ay", "cop_x", "cop_y",
    "foot_l_x", "foot_l_y", "foot_l_yaw", "foot_r_x", "foot_r_y", "foot_r_yaw",
    "ref_vx", "ref_vy", "ref_wz", "qp_iterations", "solve_us",
]
# Optional: the position of the foot in the air, drawn dashed grey as in figure 2.2.
OPTIONAL_COLUMNS = ["swing_x", "swing_y", "realisable"]
SUPPORTS = {"DS", "L", "R"}
# Two landing positions closer than this are the same footprint [m, rad].
SAME_FOOTPRINT = 1e-6


class InputError(Exception):
    """The input files are missing or malformed."""


def read_trajectory(path):
    """Returns (columns as numpy arrays, support labels) of trajectory.csv."""
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if header is None:
                raise InputError(f"{path}: empty file, expected a header row")
            header = [name.strip() for name in header]
            missing = [name for name in NUMERIC_COLUMNS + ["support"] if name not in header]
            if missing:
                raise InputError(f"{path}: missing column(s): {', '.join(missing)}")
            numeric = NUMERIC_COLUMNS + [n for n in OPTIONAL_COLUMNS if n in header]
            index = {name: header.index(name) for name in numeric + ["support"]}
            values = {name: [] for name in numeric}
            support = []
            for line, row in enumerate(reader, start=2):
                if not row:
                    continue
                if len(row) < len(header):
                    raise InputError(f"{path}:{line}: {len(row)} fields, the header has "
                                     f"{len(header)}")
                label = row[index["support"]].strip()
                if label not in SUPPORTS:
                    raise InputError(f"{path}:{line}: support: '{label}' is not DS, L or R")
                support.append(label)
                for name in numeric:
                    text = row[index[name]]
                    try:
                        values[name].append(float(text))
                    except ValueError:
                        raise InputError(f"{path}:{line}: {name}: '{text}' is not a number")
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    if not support:
        raise InputError(f"{path}: no data rows")
    return {name: np.array(v) for name, v in values.items()}, np.array(support)


def read_summary(path):
    """Returns (sole_length, sole_width, cop_margin, step_period) of summary.json."""
    try:
        with open(path) as f:
            summary = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}:{e.colno}: invalid JSON: {e.msg}")

    def number(value, key):
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise InputError(f"{path}: {key}: expected a finite number, got {value!r}")
        return float(value)

    robot = summary.get("robot") if isinstance(summary, dict) else None
    if not isinstance(robot, dict):
        raise InputError(f"{path}: robot: missing (expected a map with sole_length, sole_width, "
                         "cop_margin)")
    for key in ("sole_length", "sole_width", "cop_margin"):
        if key not in robot:
            raise InputError(f"{path}: robot.{key}: missing")
    if "step_period" not in summary:
        raise InputError(f"{path}: step_period: missing")
    step_period = number(summary["step_period"], "step_period")
    if step_period <= 0:
        raise InputError(f"{path}: step_period: must be positive, got {step_period}")
    return (number(robot["sole_length"], "robot.sole_length"),
            number(robot["sole_width"], "robot.sole_width"),
            number(robot["cop_margin"], "robot.cop_margin"), step_period)


def footprints(x, y, yaw, on_ground):
    """The distinct consecutive (x, y, yaw) of one foot while it is on the ground."""
    prints = []
    for xi, yi, ai, ground in zip(x, y, yaw, on_ground):
        if not ground:
            continue
        if prints:
            px, py, pa = prints[-1]
            if max(abs(xi - px), abs(yi - py), abs(ai - pa)) <= SAME_FOOTPRINT:
                continue
        prints.append((xi, yi, ai))
    return prints


def sole_corners(x, y, yaw, length, width):
    """The corners of a length × width rectangle centred at (x, y), turned by yaw."""
    c, s = math.cos(yaw), math.sin(yaw)
    half = [(length / 2, width / 2), (-length / 2, width / 2), (-length / 2, -width / 2),
            (length / 2, -width / 2)]
    return [(x + c * u - s * v, y + s * u + c * v) for u, v in half]


def plot_top_view(data, support, sole_length, sole_width, cop_margin, out_path):
    fig, ax = plt.subplots(figsize=(10, 6))
    feet = [("l", "L", "tab:blue", "left foot"), ("r", "R", "tab:green", "right foot")]
    for side, label, colour, name in feet:
        on_ground = (support == "DS") | (support == label)
        prints = footprints(data[f"foot_{side}_x"], data[f"foot_{side}_y"],
                            data[f"foot_{side}_yaw"], on_ground)
        for i, (x, y, yaw) in enumerate(prints):
            ax.add_patch(Polygon(sole_corners(x, y, yaw, sole_length, sole_width), closed=True,
                                 fill=False, edgecolor=colour, linewidth=1.0,
                                 label=f"{name} ({len(prints)} footprints)" if i == 0 else None))
            inner_length, inner_width = sole_length - 2 * cop_margin, sole_width - 2 * cop_margin
            if inner_length > 0 and inner_width > 0:
                ax.add_patch(Polygon(sole_corners(x, y, yaw, inner_length, inner_width),
                                     closed=True, fill=False, edgecolor=colour, linewidth=0.5,
                                     linestyle=":"))
    if "swing_x" in data and "swing_y" in data:
        in_air = support != "DS"
        ax.plot(np.where(in_air, data["swing_x"], np.nan),
                np.where(in_air, data["swing_y"], np.nan), color="grey", linestyle="--",
                linewidth=0.8, label="foot in the air")
    ax.plot(data["cop_x"], data["cop_y"], color="black", linewidth=1.0, label="CoP")
    ax.plot(data["com_x"], data["com_y"], color="red", linewidth=1.5, label="CoM")
    if "realisable" in data and np.any(data["realisable"] == 0):
        # Samples whose waist and feet the biped's legs cannot take (summary.json: realisability).
        bad = data["realisable"] == 0
        ax.plot(data["com_x"][bad], data["com_y"][bad], linestyle="none", marker="x", color="magenta",
                markersize=5, label=f"CoM of samples not realisable on the biped ({int(bad.sum())})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Top view: footprints (dotted: CoP area within the margin), CoP and CoM")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="best", fontsize="small")
    fig.tight_layout()
    fig.savefig(out_path, dpi=150)
    plt.close(fig)


def two_step_mean_velocity(t, position, step_period):
    """(c(t) - c(t - 2 T_s)) / (2 T_s), NaN where the window reaches before the first sample."""
    window = 2 * step_period
    mean = np.full_like(position, np.nan)
    inside = t - window >= t[0] - 1e-9
    mean[inside] = (position[inside] - np.interp(t[inside] - window, t, position)) / window
    return mean


def plot_velocity(data, step_period, out_path):
    t = data["t"]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    panels = [("forward", "x"), ("lateral", "y")]
    for ax, (title, axis) in zip(axes, panels):
        ax.plot(t, data[f"com_v{axis}"], color="red", linewidth=1.2, label="CoM velocity")
        ax.plot(t, two_step_mean_velocity(t, data[f"com_{axis}"], step_period), color="green",
                linewidth=1.2, label=f"mean over two steps ({2 * step_period:g} s)")
        ax.step(t, data[f"ref_v{axis}"], where="post", color="blue", linestyle="--",
                linewidth=1.0, label="reference")
        ax.set_ylabel(f"{title} velocity [m/s]")
        ax.grid(True, linewidth=0.3)
        ax.legend(loc="best", fontsize="small")
    axes[0].set_title("CoM velocity, two-step mean velocity (2.29) and reference (2.26)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out_path, dpi=150)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(f"usage: {argv[0]} DIR  (reads DIR/trajectory.csv and DIR/summary.json)",
              file=sys.stderr)
        return 1
    directory = argv[1]
    try:
        if not os.path.isdir(directory):
            raise InputError(f"{directory}: not a directory")
        data, support = read_trajectory(os.path.join(directory, "trajectory.csv"))
        sole_length, sole_width, cop_margin, step_period = read_summary(
            os.path.join(directory, "summary.json"))
    except InputError as e:
        print(f"plot_walk: {e}", file=sys.stderr)
        return 1
    plot_top_view(data, support, sole_length, sole_width, cop_margin,
                  os.path.join(directory, "top_view.png"))
    plot_velocity(data, step_period, os.path.join(directory, "velocity.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
