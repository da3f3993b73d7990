#!/usr/bin/python3
"""Plots the coupled two-mass oscillator: computed positions against the exact solution.

Reads a CSV with a header containing at least the columns t, x1, x2, x1_exact, x2_exact (other
columns are ignored) and writes a PNG with two panels: positions (computed as lines, exact as
dashed lines) and the absolute errors on a log axis. Prints the largest error of each mass.

Usage: tools/plot_oscillator.py oscillator.csv [-o oscillator.png] [--title TEXT]
"""
import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLUMNS = ("t", "x1", "x2", "x1_exact", "x2_exact")


def read_columns(path, names):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [n for n in names if n not in (reader.fieldnames or [])]
        if missing:
            raise SystemExit(f"{path}: missing column(s) {', '.join(missing)}; "
                             f"found {', '.join(reader.fieldnames or [])}")
        rows = [[float(r[n]) for n in names] for r in reader]
    if not rows:
        raise SystemExit(f"{path}: no data rows")
    data = np.array(rows)
    return {n: data[:, i] for i, n in enumerate(names)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("-o", "--output", help="PNG path (default: CSV path with .png)")
    parser.add_argument("--title", default="Coupled two-mass oscillator")
    args = parser.parse_args()
    out = Path(args.output) if args.output else Path(args.csv).with_suffix(".png")
    c = read_columns(args.csv, COLUMNS)

    fig, (ax, ax_err) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True,
                                     gridspec_kw={"height_ratios": [2, 1]})
    for k, color in ((1, "tab:blue"), (2, "tab:orange")):
        ax.plot(c["t"], c[f"x{k}"], color=color, label=f"mass {k} (coupled)")
        ax.plot(c["t"], c[f"x{k}_exact"], color="k" if k == 1 else "0.45", ls="--", lw=1,
                label=f"mass {k} (exact)")
        err = np.abs(c[f"x{k}"] - c[f"x{k}_exact"])
        ax_err.semilogy(c["t"], np.maximum(err, 1e-300), color=color, label=f"mass {k}")
        print(f"max |x{k} - x{k}_exact| = {err.max():.6e} m")
    ax.set_ylabel("position (m)")
    ax.set_title(args.title)
    ax.legend(loc="upper right", fontsize="small", ncol=2)
    ax.grid(alpha=0.3)
    ax_err.set_xlabel("time (s)")
    ax_err.set_ylabel("|error| (m)")
    ax_err.legend(loc="lower right", fontsize="small")
    ax_err.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
