#!/usr/bin/python3
"""Runs tools/h5_summary.py, plot_oscillator.py and plot_sweep.py on known inputs and checks
their output: printed min/max and errors against the values the inputs were built from, PNG
signature and size, and non-zero exit status on bad input.

Usage: check_tools.py TOOLS_DIR SAMPLE_DIR WORK_DIR
"""
import csv
import math
import re
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

failures = []


def expect(cond, msg):
    if not cond:
        failures.append(msg)


def run(tool, *args):
    p = subprocess.run([sys.executable, str(tool), *map(str, args)], capture_output=True,
                       text=True, timeout=90)
    return p.returncode, p.stdout + p.stderr


def png_size(path):
    """(width, height) from the PNG IHDR chunk, or None if not a PNG."""
    if not Path(path).exists():
        return None
    data = Path(path).read_bytes()[:24]
    if len(data) < 24 or data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", data[16:24])


def check_h5_summary(tools, sample, work):
    rc, out = run(tools / "h5_summary.py", sample / "fluid_000001.h5", sample / "solid_000001.h5")
    expect(rc == 0, f"h5_summary on sample files: exit {rc}\n{out}")
    expect(re.search(r"\bp  shape=\(4, 5, 6\)", out), f"h5_summary: no p (4,5,6) line\n{out}")
    expect("@step = 1" in out and "@time = 0.25" in out, f"h5_summary: attributes missing\n{out}")
    # u = x at cell centres: min/max are the first and last centres (origin -0.5, dx 0.25).
    expect(re.search(r"\bu  shape=\(4, 5, 6\) dtype=float64  min=-0\.375 max=0\.875", out),
           f"h5_summary: wrong u range\n{out}")
    expect(re.search(r"particles/id  shape=\(13,\) dtype=int64  min=7 max=19", out),
           f"h5_summary: wrong id range (2 ranks: 5 + 8 points)\n{out}")
    bad = work / "nan.h5"
    with h5py.File(bad, "w") as f:
        f["a"] = np.array([1.0, np.nan, 3.0])
    rc, out = run(tools / "h5_summary.py", bad)
    expect(rc == 1 and "NON-FINITE=1" in out and "min=1 max=3" in out,
           f"h5_summary must flag NaN: exit {rc}\n{out}")


def check_plot_oscillator(tools, work):
    # Two equal masses, springs k-m-k-m-k: normal modes w1 = sqrt(k/m), w2 = sqrt(3k/m).
    w1, w2 = 1.0, math.sqrt(3.0)
    path = work / "oscillator.csv"
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "x1", "x2", "x1_exact", "x2_exact", "extra"])
        for i in range(401):
            t = 0.05 * i
            a, b = 0.5 * math.cos(w1 * t), 0.5 * math.cos(w2 * t)
            x1e, x2e = a + b, a - b
            w.writerow([t, x1e + 1e-4 * math.sin(t), x2e - 2e-3 * math.sin(t), x1e, x2e, 0])
    png = work / "osc.png"
    rc, out = run(tools / "plot_oscillator.py", path, "-o", png)
    expect(rc == 0, f"plot_oscillator: exit {rc}\n{out}")
    m1 = re.search(r"max \|x1 - x1_exact\| = (\S+)", out)
    m2 = re.search(r"max \|x2 - x2_exact\| = (\S+)", out)
    expect(m1 and abs(float(m1.group(1)) - 1e-4) < 1e-6, f"plot_oscillator: x1 error\n{out}")
    expect(m2 and abs(float(m2.group(1)) - 2e-3) < 1e-5, f"plot_oscillator: x2 error\n{out}")
    expect(png_size(png) == (960, 780), f"plot_oscillator: PNG size {png_size(png)}")
    broken = work / "broken.csv"
    broken.write_text("t,x1\n0,1\n")
    rc, out = run(tools / "plot_oscillator.py", broken)
    expect(rc != 0 and "missing column" in out, f"plot_oscillator must reject {broken}\n{out}")


def check_plot_sweep(tools, work):
    path = work / "sweep.csv"
    path.write_text("label,wall_time_s,error\n"
                    "explicit:dt=1e-2,0.5,1e-2\nexplicit:dt=1e-3,4.0,1e-4\n"
                    "implicit:dt=1e-2,1.5,1e-3\nimplicit:dt=1e-3,9.0,1e-6\n"
                    "broken,0,1e-3\n")
    png = work / "sweep.png"
    rc, out = run(tools / "plot_sweep.py", path, "-o", png)
    expect(rc == 0, f"plot_sweep: exit {rc}\n{out}")
    expect("explicit: 2 point(s), error 1.000e-04..1.000e-02" in out, f"plot_sweep\n{out}")
    expect("implicit: 2 point(s), error 1.000e-06..1.000e-03" in out, f"plot_sweep\n{out}")
    expect("skipping broken" in out, f"plot_sweep: non-positive time not reported\n{out}")
    expect(png_size(png) == (840, 600), f"plot_sweep: PNG size {png_size(png)}")


def main():
    tools, sample, work = (Path(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    check_h5_summary(tools, sample, work)
    check_plot_oscillator(tools, work)
    check_plot_sweep(tools, work)
    if failures:
        print("FAILED:\n" + "\n".join(failures))
        return 1
    print("tools OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
