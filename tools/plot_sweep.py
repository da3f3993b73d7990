#!/usr/bin/python3
"""Log-log plot of error against wall time for a parameter sweep (run time vs. accuracy).

Reads a CSV with columns label, wall_time_s, error (other columns ignored). A label of the form
"SERIES:POINT" (e.g. "explicit:dt=1e-3") puts the row in series SERIES; rows of one series are
joined by a line in order of wall time and each point is annotated with POINT. Labels without
':' form one series named after the CSV file. Rows with non-positive time or error are reported
and skipped (they cannot sit on a log axis).

Usage: tools/plot_sweep.py sweep.csv [-o sweep.png] [--title TEXT]
"""
import argparse
import csv
import math
import sys
from collections import OrderedDict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_sweep(path):
    series = OrderedDict()
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        need = ("label", "wall_time_s", "error")
        missing = [n for n in need if n not in (reader.fieldnames or [])]
        if missing:
            raise SystemExit(f"{path}: missing column(s) {', '.join(missing)}")
        for row in reader:
            label = row["label"].strip()
            t, e = float(row["wall_time_s"]), float(row["error"])
            if not (t > 0 and e > 0 and math.isfinite(t) and math.isfinite(e)):
                print(f"skipping {label}: wall_time_s={t}, error={e}", file=sys.stderr)
                continue
            name, sep, point = label.partition(":")
            if not sep:
                name, point = Path(path).stem, label
            series.setdefault(name, []).append((t, e, point))
    if not series:
        raise SystemExit(f"{path}: no plottable rows")
    return series


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("-o", "--output", help="PNG path (default: CSV path with .png)")
    parser.add_argument("--title", default="Run time against error")
    args = parser.parse_args()
    out = Path(args.output) if args.output else Path(args.csv).with_suffix(".png")
    series = read_sweep(args.csv)

    fig, ax = plt.subplots(figsize=(7, 5))
    for name, points in series.items():
        points.sort()
        ts, es, labels = zip(*points)
        ax.loglog(ts, es, marker="o", label=name)
        for t, e, lab in points:
            ax.annotate(lab, (t, e), textcoords="offset points", xytext=(4, 4), fontsize=7)
        print(f"{name}: {len(points)} point(s), error {min(es):.3e}..{max(es):.3e}, "
              f"wall time {min(ts):.3g}..{max(ts):.3g} s")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("error")
    ax.set_title(args.title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
