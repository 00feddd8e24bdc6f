#!/usr/bin/python3
"""Converts QPs of the qpsolvers benchmarks (mpc_qpbenchmark's .npz files) to stride's dense QP
files (solvers/qp/qp_file.hpp), for `stride qp solve`.

An .npz holds the problem

    min ½ xᵀ P x + qᵀ x   s.t.   G x ≤ h,   A x = b,   lb ≤ x ≤ ub

under the keys P, q, G, h, A, b, lb, ub; an absent part is stored as None (a pickled 0-d object
array) or left out. P and q are required. Pickled entries are not unpickled (pickle runs code
from the file): as qpsolvers' own loader does, such an entry reads as None. --allow-pickle
unpickles them, for files you trust that store sparse matrices (anything with .toarray() is
made dense). stride's form stacks the rows as [G; A] with lbA = [-inf; b], ubA = [h; b]. A row
or matrix of the wrong shape, a NaN, an infinite b, or a bound that no x can meet (h = -inf,
lb = +inf, ub = -inf) is an error naming the file and key.

    /usr/bin/python3 tools/npz_to_qp.py FILE.npz... --out DIR [--allow-pickle]   # DIR/<stem>.json

Exit status: 0 all converted; 2 a file that is not such a QP (the message names the file and key).
"""
import argparse
import json
import math
import os
import sys

import numpy as np


class QpError(Exception):
    pass


def part(data, key, path):
    """The array under key, or None if absent or stored as None (or pickled, without --allow-pickle)."""
    if key not in data.files:
        return None
    try:
        value = data[key]
    except ValueError:  # an object array while pickles are not allowed: qpsolvers reads it as None
        return None
    except Exception as e:
        raise QpError(f"{path}: {key}: cannot read ({e})")
    if value.dtype == object and value.shape == ():
        value = value.item()
        if value is None:
            return None
        if hasattr(value, "toarray"):
            value = value.toarray()
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise QpError(f"{path}: {key}: not a numeric array ({e})")
    if np.isnan(array).any():
        raise QpError(f"{path}: {key}: contains NaN")
    return array


def matrix(M, rows, n, key, path):
    """M as rows x n: a 1-D M is one row; otherwise its shape must be exactly that."""
    if M.ndim == 1 and rows == 1 and M.size == n:
        return M.reshape(1, n)
    if M.shape != (rows, n):
        raise QpError(f"{path}: {key} is {M.shape}, needs ({rows}, {n}) (one row per entry of its vector, n = {n})")
    if not np.isfinite(M).all():
        raise QpError(f"{path}: {key}: contains an infinite entry")
    return M


def side(value, lower, key, path):
    """A bound entry: None for no bound on that side; a side no x can meet is an error."""
    if math.isinf(value):
        if (value < 0) == lower:
            return None
        raise QpError(f"{path}: {key}: {'+' if value > 0 else '-'}inf as a{' lower' if lower else 'n upper'} bound "
                      "leaves no feasible x")
    return float(value)


def convert(path, allow_pickle=False):
    try:
        data = np.load(path, allow_pickle=allow_pickle)
    except Exception as e:  # not a zip / not an npz
        raise QpError(f"{path}: cannot read as .npz ({e})")
    if not hasattr(data, "files"):
        raise QpError(f"{path}: a single array, not an .npz of named parts")
    unknown = [k for k in data.files if k not in ("P", "q", "G", "h", "A", "b", "lb", "ub")]
    if unknown:
        raise QpError(f"{path}: unknown keys {unknown} (expected P, q, G, h, A, b, lb, ub)")
    P, q = part(data, "P", path), part(data, "q", path)
    if P is None or q is None:
        raise QpError(f"{path}: P and q are required")
    q = q.reshape(-1)
    n = q.size
    if P.shape != (n, n):
        raise QpError(f"{path}: P is {P.shape}, q has {n} entries: P must be {n} x {n}")
    if not (np.isfinite(P).all() and np.isfinite(q).all()):
        raise QpError(f"{path}: P and q must be finite")
    rows, lower, upper = [], [], []
    for matrix_key, vector_key, equality in (("G", "h", False), ("A", "b", True)):
        M, v = part(data, matrix_key, path), part(data, vector_key, path)
        if (M is None) != (v is None):
            raise QpError(f"{path}: {matrix_key} and {vector_key} must be given together")
        if M is None:
            continue
        v = v.reshape(-1)
        M = matrix(M, v.size, n, matrix_key, path)
        if equality and not np.isfinite(v).all():
            raise QpError(f"{path}: {vector_key}: an infinite right-hand side of an equality")
        rows += M.tolist()
        upper += [side(x, False, vector_key, path) for x in v]
        lower += [side(x, True, vector_key, path) for x in v] if equality else [None] * v.size
    qp = {"format": "stride-dense-qp", "version": 1, "name": os.path.splitext(os.path.basename(path))[0],
          "H": P.tolist(), "g": q.tolist()}
    if rows:
        qp.update({"A": rows, "lbA": lower, "ubA": upper})
    for key in ("lb", "ub"):
        v = part(data, key, path)
        if v is not None:
            v = v.reshape(-1)
            if v.size != n:
                raise QpError(f"{path}: {key} has {v.size} entries, n = {n}")
            qp[key] = [side(x, key == "lb", key, path) for x in v]
    return qp


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+", help=".npz files")
    parser.add_argument("--out", required=True, help="folder for the .json files")
    parser.add_argument("--allow-pickle", action="store_true", help="unpickle object entries (trusted files only)")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    status, written = 0, {}
    for path in args.files:
        try:
            qp = convert(path, args.allow_pickle)
            if qp["name"] in written:
                raise QpError(f"{path}: its name {qp['name']} is also {written[qp['name']]}'s; the outputs would collide")
        except QpError as e:
            print(f"npz_to_qp: {e}", file=sys.stderr)
            status = 2
            continue
        written[qp["name"]] = path
        target = os.path.join(args.out, qp["name"] + ".json")
        with open(target, "w") as f:
            json.dump(qp, f, allow_nan=False)
        print(f"wrote {target}")
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
