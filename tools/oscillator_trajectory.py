#!/usr/bin/env python3
"""Joins the two masses' trajectories (RUN/mass1.csv, RUN/mass2.csv: t,x,v,x_exact) into
RUN/trajectory.csv with the columns t,x1,x2,x1_exact,x2_exact that plot_oscillator.py reads.

Usage: tools/oscillator_trajectory.py RUN_DIR [--mass1 NAME] [--mass2 NAME]"""
import argparse
import csv
import os


def read(path):
    with open(path, newline="") as f:
        return {float(r["t"]): r for r in csv.DictReader(f)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--mass1", default="mass1")
    ap.add_argument("--mass2", default="mass2")
    a = ap.parse_args()
    m1 = read(os.path.join(a.run_dir, a.mass1 + ".csv"))
    m2 = read(os.path.join(a.run_dir, a.mass2 + ".csv"))
    times = sorted(set(m1) & set(m2))
    if not times:
        raise SystemExit(f"{a.run_dir}: the two trajectories share no time")
    out = os.path.join(a.run_dir, "trajectory.csv")
    with open(out + ".tmp", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "x1", "x2", "x1_exact", "x2_exact"])
        for t in times:
            w.writerow([repr(t), m1[t]["x"], m2[t]["x"], m1[t]["x_exact"], m2[t]["x_exact"]])
    os.replace(out + ".tmp", out)
    print(f"wrote {out} ({len(times)} rows)")


if __name__ == "__main__":
    main()
