#!/usr/bin/python3
"""Prints the groups, datasets (shape, type, min/max, NaN count) and attributes of HDF5 files.

Usage: tools/h5_summary.py FILE.h5 [FILE.h5 ...]
Exit status 1 if a file cannot be read or a dataset holds NaN/Inf (useful as a quick
post-run sanity check).
"""
import argparse
import sys

import h5py
import numpy as np


def fmt_attr(value):
    if isinstance(value, bytes):
        return value.decode(errors="replace")
    if isinstance(value, np.ndarray) and value.size == 1:
        return fmt_attr(value.item())
    return str(value)


def print_attrs(obj, indent):
    for key, value in obj.attrs.items():
        print(f"{indent}@{key} = {fmt_attr(value)}")


def summarize(path):
    """Returns the number of datasets with non-finite values."""
    bad = 0
    with h5py.File(path, "r") as f:
        print(f"{path}")
        print_attrs(f, "  ")

        def visit(name, obj):
            nonlocal bad
            depth = "  " * (name.count("/") + 1)
            if isinstance(obj, h5py.Group):
                print(f"{depth}{name}/")
                print_attrs(obj, depth + "  ")
                return
            data = obj[()]
            line = f"{depth}{name}  shape={data.shape} dtype={data.dtype}"
            if data.size and np.issubdtype(data.dtype, np.number):
                finite = np.isfinite(data) if np.issubdtype(data.dtype, np.floating) else None
                n_bad = 0 if finite is None else int(data.size - np.count_nonzero(finite))
                values = data if finite is None else data[finite]
                if values.size:
                    line += f"  min={values.min():.6g} max={values.max():.6g}"
                if n_bad:
                    line += f"  NON-FINITE={n_bad}"
                    bad += 1
            elif data.size == 0:
                line += "  (empty)"
            print(line)
            print_attrs(obj, depth + "  ")

        f.visititems(visit)
    return bad


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+")
    args = parser.parse_args()
    status = 0
    for path in args.files:
        try:
            if summarize(path):
                status = 1
        except OSError as e:
            print(f"{path}: cannot read: {e}", file=sys.stderr)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
