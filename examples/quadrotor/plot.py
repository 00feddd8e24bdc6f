"""Plots the quadrotor's closed loop: plot.py CLOSED_LOOP.csv OUT.png (examples/quadrotor)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    column = {key: [float(r[key]) for r in rows] for key in rows[0]}
    fig, (path, thrust) = plt.subplots(1, 2, figsize=(10, 4))
    path.plot(column["y"], column["z"], marker=".", markersize=3)
    path.plot([1.0], [1.0], "r*", markersize=12, label="target")
    path.set_xlabel("y [m]")
    path.set_ylabel("z [m]")
    path.set_title("path (RTI, closed loop)")
    path.axis("equal")
    path.legend()
    thrust.step(column["t"], column["u1"], where="post", label="u1 (left)")
    thrust.step(column["t"], column["u2"], where="post", label="u2 (right)")
    thrust.set_xlabel("t [s]")
    thrust.set_ylabel("thrust [N]")
    thrust.legend()
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot.py CLOSED_LOOP.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
