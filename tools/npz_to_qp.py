#!/usr/bin/python3
"""Converts QPs of the qpsolvers benchmarks (mpc_qpbenchmark's .npz files) to stride's dense QP
files (solvers/qp/qp_file.hpp), for `stride qp solve`.

An .npz holds the problem

    min ½ xᵀ P x + qᵀ x   s.t.   G x ≤ h,   A x = b,   lb ≤ x ≤ ub

under the keys P, q, G, h, A, b, lb, ub; an absent part is stored as None (a pickled 0-d object
array) or left out. P and q are required. Dense arrays are read as they are; a stored sparse
matrix (anything with .toarray()) is made dense. stride's form stacks the rows as
[G; A] with lbA = [-inf; b], ubA = [h; b].

    /usr/bin/python3 tools/npz_to_qp.py FILE.npz... --out DIR     # DIR/<stem>.json per file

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
    """The array under key, or None if absent or stored as None."""
    if key not in data.files:
        return None
    value = data[key]
    if value.dtype == object and value.shape == ():
        value = value.item()
        if value is None:
            return None
        if hasattr(value, "toarray"):
            value = value.toarray()
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise QpError(f"{path}: {key}: not a numeric array ({e})")


def bound(value):
    return None if math.isinf(value) else float(value)


def convert(path):
    try:
        data = np.load(path, allow_pickle=True)
    except Exception as e:  # not a zip / not an npz
        raise QpError(f"{path}: cannot read as .npz ({e})")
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
    rows, lower, upper = [], [], []
    for matrix_key, vector_key, equality in (("G", "h", False), ("A", "b", True)):
        M, v = part(data, matrix_key, path), part(data, vector_key, path)
        if (M is None) != (v is None):
            raise QpError(f"{path}: {matrix_key} and {vector_key} must be given together")
        if M is None:
            continue
        M = M.reshape(-1, n) if M.size else np.zeros((0, n))
        v = v.reshape(-1)
        if M.shape[1] != n or M.shape[0] != v.size:
            raise QpError(f"{path}: {matrix_key} is {M.shape}, {vector_key} has {v.size} entries (n = {n})")
        rows += M.tolist()
        upper += [bound(x) for x in v]
        lower += [bound(x) for x in v] if equality else [None] * v.size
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
            qp[key] = [bound(x) for x in v]
    return qp


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+", help=".npz files")
    parser.add_argument("--out", required=True, help="folder for the .json files")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    status = 0
    for path in args.files:
        try:
            qp = convert(path)
        except QpError as e:
            print(f"npz_to_qp: {e}", file=sys.stderr)
            status = 2
            continue
        target = os.path.join(args.out, qp["name"] + ".json")
        with open(target, "w") as f:
            json.dump(qp, f)
        print(f"wrote {target}")
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
