#!/usr/bin/python3
"""Run time against error of the fluid solver (issue 3): plot and RESULTS.md rows.

Reads fluid_sweep.csv written by `fluid_verify sweep CONFIG_DIR OUT_DIR` (columns case,
cells_across, diffusion, dt_s, dt_over_viscous_limit, steps, wall_s, error), or runs it first
with --run BIN_DIR. Writes a log-log plot of error against wall time (one panel per case, one
line per grid and diffusion treatment, points along Δt) and prints, per case and grid, the
cheapest setting as a markdown table row for bench/RESULTS.md.

Usage: tools/plot_fluid_sweep.py [--run BUILD/bin] [--csv OUT/fluid_sweep.csv] [-o fluid_sweep.png]
"""
import argparse
import csv
import os
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    root = Path(__file__).resolve().parent.parent
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", help="build bin directory: run fluid_verify sweep first")
    ap.add_argument("--csv", default="fluid_sweep_out/fluid_sweep.csv")
    ap.add_argument("-o", "--output", default="fluid_sweep.png")
    args = ap.parse_args()
    csv_path = Path(args.csv)
    if args.run:
        out = csv_path.parent
        env = dict(os.environ, OMPI_MCA_btl_tcp_if_include="lo", OMPI_MCA_oob_tcp_if_include="lo",
                   OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        subprocess.run([str(Path(args.run) / "fluid_verify"), "sweep", str(root / "configs" / "verification"),
                        str(out)], check=True, env=env)
    rows = list(csv.DictReader(open(csv_path, newline="")))
    if not rows:
        sys.exit(f"{csv_path}: no rows")
    cases = sorted({r["case"] for r in rows})
    fig, axes = plt.subplots(1, len(cases), figsize=(6 * len(cases), 4.5), squeeze=False)
    for ax, case in zip(axes[0], cases):
        lines = defaultdict(list)
        for r in rows:
            if r["case"] == case:
                lines[(int(r["cells_across"]), r["diffusion"])].append(r)
        for (n, diffusion), pts in sorted(lines.items()):
            pts.sort(key=lambda r: float(r["wall_s"]))
            ax.loglog([float(p["wall_s"]) for p in pts], [float(p["error"]) for p in pts],
                      "o-" if diffusion == "explicit" else "s--", label=f"N={n} {diffusion}")
            for p in pts:
                ax.annotate(f'{float(p["dt_over_viscous_limit"]):.2g}', (float(p["wall_s"]), float(p["error"])),
                            fontsize=6, textcoords="offset points", xytext=(3, 3))
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("error (L2 of u for tgv, max outlet error for channel)")
        ax.set_title(f"{case}: labels = dt / explicit viscous limit")
        ax.legend(fontsize=7)
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")
    print("| case | N | cheapest setting | dt (s) | dt/visc. limit | wall (s) | error |")
    print("|---|---|---|---|---|---|---|")
    best = {}
    for r in rows:
        key = (r["case"], int(r["cells_across"]))
        if key not in best or float(r["wall_s"]) < float(best[key]["wall_s"]):
            best[key] = r
    for (case, n), r in sorted(best.items()):
        print(f'| {case} | {n} | {r["diffusion"]} | {float(r["dt_s"]):.3g} | '
              f'{float(r["dt_over_viscous_limit"]):.3g} | {float(r["wall_s"]):.3g} | {float(r["error"]):.3g} |')


if __name__ == "__main__":
    main()
