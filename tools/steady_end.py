#!/usr/bin/python3
"""When a phase's steady end ([[schedule]] steady_metric) would trigger on a finished run, for
chosen tolerances and spans: the coupler's criterion (coupler/steady_watch.hpp) applied to a
history.csv column. For each (tolerance, span) it prints the window edge t at which the range of
the metric over the last span is at most tolerance · |m(t)|, the value there, and its relative
difference from the column's last value (the run's end: "error" against a longer run).

    tools/steady_end.py RUN_DIR [--metric fluid.permeability] [--phase 0]
                        [--tolerance 1e-3 1e-4] [--span 0.5 1.0] [--json FILE]

Only the rows of --phase (history.csv's phase column) are read; the first row of the run (t = 0,
no flow yet) is skipped. Exit 1 when the column or the phase is missing."""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import porous_common as pc  # noqa: E402


def first_steady(t, v, tolerance, span, eps=1e-12):
    """Index n of the first window end at which the values from the newest one at or before
    t[n] − span on (it included) vary by at most tolerance · |v[n]|; None when none does."""
    ref = 0
    for n in range(len(t)):
        while ref + 1 <= n and t[ref + 1] <= t[n] - span + eps:
            ref += 1
        if t[ref] > t[n] - span + eps:
            continue
        window = v[ref:n + 1]
        if not all(math.isfinite(x) for x in window):  # as the coupler: a span with a NaN is not steady
            continue
        lo, hi = min(window), max(window)
        if (hi - lo) <= tolerance * abs(v[n]):
            return n
    return None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--metric", default="fluid.permeability")
    ap.add_argument("--phase", type=int, default=0)
    ap.add_argument("--tolerance", type=float, nargs="+", default=[1e-3, 1e-4])
    ap.add_argument("--span", type=float, nargs="+", default=[0.5, 1.0])
    ap.add_argument("--json", help="also write the rows to this file")
    a = ap.parse_args(argv)
    h = pc.read_csv_columns(os.path.join(a.run_dir, "history.csv"))
    if a.metric not in h:
        print(f"steady_end: {a.run_dir}/history.csv has no column {a.metric}", file=sys.stderr)
        return 1
    sel = (h["phase"] == a.phase) & (h["window"] > 0) if "phase" in h else h["window"] > 0
    t, v = [float(x) for x in h["t1"][sel]], [float(x) for x in h[a.metric][sel]]
    if not t:
        print(f"steady_end: no windows of phase {a.phase} in {a.run_dir}/history.csv", file=sys.stderr)
        return 1
    last = v[-1]
    rows = []
    print(f"{a.metric}, phase {a.phase}: {len(t)} windows to t = {t[-1]:.6g} s, last value {last:.7g}")
    for tol in a.tolerance:
        for span in a.span:
            n = first_steady(t, v, tol, span)
            row = {"tolerance": tol, "span": span, "t": t[n] if n is not None else None,
                   "windows": n + 1 if n is not None else None, "value": v[n] if n is not None else None,
                   "difference_from_last": (v[n] - last) / last if n is not None else None}
            rows.append(row)
            if n is None:
                print(f"  tolerance {tol:g} over {span:g} s: not steady by t = {t[-1]:.6g} s")
            else:
                print(f"  tolerance {tol:g} over {span:g} s: steady at t = {t[n]:.6g} s (window {n + 1} of the phase), "
                      f"value {v[n]:.7g}, {100 * row['difference_from_last']:+.3g}% from the last")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
