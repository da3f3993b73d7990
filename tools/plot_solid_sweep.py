#!/usr/bin/python3
"""Run time against error for the solid wave-in-bar case (issue 4).

Reads one or more sweep.csv files written by verify_solid_wave (columns n_section, m,
spacing_m, horizon_m, wall_s, speed_error_rel, k_delta_max) and plots the relative pulse-speed
error against wall time and against the spacing, one curve per (file, m).

Usage: tools/plot_solid_sweep.py OUT.png SWEEP.csv[:LABEL] [SWEEP.csv[:LABEL] ...]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 1
    out = argv[1]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for spec in argv[2:]:
        path, _, label = spec.partition(":")
        rows = list(csv.DictReader(open(path)))
        for m in sorted({r["m"] for r in rows}):
            sel = [r for r in rows if r["m"] == m]
            wall = [float(r["wall_s"]) for r in sel]
            err = [float(r["speed_error_rel"]) for r in sel]
            h = [float(r["spacing_m"]) * 1e3 for r in sel]
            name = f"{label or path} m={float(m):g}"
            ax1.loglog(wall, err, "o-", label=name)
            ax2.loglog(h, err, "o-", label=name)
    ax1.set_xlabel("wall time (s)")
    ax1.set_ylabel("relative pulse-speed error")
    ax2.set_xlabel("spacing Δ_s (mm)")
    ax2.set_ylabel("relative pulse-speed error")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Solid: longitudinal wave in a bar vs √(E/ρ)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
