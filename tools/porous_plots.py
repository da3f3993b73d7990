#!/usr/bin/python3
"""Plots and a summary of one porous-channel run (DESIGN.md §4 "Scene diagnostics").

usage: porous_plots.py OUT [--levels 0.997 0.999]

Reads OUT/scene.toml, the participants' window_metrics.csv and the last fluid/particle HDF5
snapshots (tools/porous_common.py) and writes into OUT:
  porosity_permeability.png  porosity and k/D² against t/t0 (t0 = h/U_b), with the
                             Kozeny–Carman estimate k_KC/D² = φ³/(180 (1 − φ)²) of the same φ;
  stress_pdf.png             PDF and CDF of σ/(ρ_f U_b²) (largest principal stress) of the first
                             particle snapshot (the calibration's, before fracture) and the last
                             (after), σ_f marked at each CDF level;
  midplane.png               |u| on the fluid's mid z-plane and the particles' damage projected
                             along z, most damaged on top (last snapshots; removed particles left out);
  porous_summary.json        the numbers behind them (k at the first window, k_KC, σ_f, ...).
A missing input skips its plot (and says so); nothing is made up.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import porous_common as pc  # noqa: E402


def write_json_atomic(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=2, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def phase_starts(out):
    """Start times of the phases after the first (the coupler's history.csv phase column)."""
    hist = os.path.join(out, "history.csv")
    if not os.path.exists(hist):
        return []
    h = pc.read_csv_columns(hist)
    if "phase" not in h or not h["phase"].size:
        return []
    return [float(x) for x in h["t0"][1:][np.diff(h["phase"]) != 0]]


def history_plot(out, fluid, solid, t0, diameter, summary):
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    phi0 = None
    if solid is not None and "porosity" in solid:
        ax1.plot(solid["t"] / t0, solid["porosity"], "-", color="C0")
        phi0 = float(solid["porosity"][0])
        summary["porosity_first"] = phi0
        summary["porosity_last"] = float(solid["porosity"][-1])
        summary["broken_bonds_last"] = float(solid.get("broken_bonds", [np.nan])[-1])
    ax1.set_ylabel("porosity φ")
    ax1.grid(alpha=0.3)
    kd2 = np.zeros(0)
    if fluid is not None and "permeability" in fluid:
        ok = np.isfinite(fluid["permeability"])  # t = 0 (no flow yet, Δp = 0) gives NaN
        k, tk = fluid["permeability"][ok], fluid["t"][ok]
        kd2 = k / diameter**2 if diameter > 0 else k
        ax2.plot(tk / t0, kd2, "-", color="C1", label="Darcy k = Q L μ/(S Δp)")
        if k.size:
            summary["permeability_first"] = float(k[0])
            summary["permeability_last"] = float(k[-1])
        if diameter > 0 and solid is not None and "porosity" in solid:
            kc = pc.kozeny_carman(diameter, solid["porosity"]) / diameter**2
            ax2.plot(solid["t"] / t0, kc, "--", color="C2", label="Kozeny–Carman φ³/(180(1−φ)²)")
            summary["kozeny_carman_first"] = float(kc[0] * diameter**2)
            if k.size:
                summary["permeability_over_kozeny_carman_first"] = float(k[0] / (kc[0] * diameter**2))
            # The sanity check before fracture: the developed rigid-phase flow (its last window)
            # against Kozeny–Carman of the same porosity.
            starts = phase_starts(out)
            t_rigid = starts[0] if starts else float(tk[-1]) if k.size else 0.0
            rk = tk <= t_rigid + 1e-12
            if rk.any():
                i = int(np.argmin(np.abs(solid["t"] - tk[rk][-1])))
                k_r, kc_r = float(k[rk][-1]), float(kc[i] * diameter**2)
                summary["permeability_rigid"] = k_r
                summary["kozeny_carman_rigid"] = kc_r
                summary["permeability_over_kozeny_carman_rigid"] = k_r / kc_r
                ax2.plot([tk[rk][-1] / t0], [k_r / diameter**2], "o", color="C1",
                         label=f"end of the first phase: k/k_KC = {k_r / kc_r:.2f}")
        ax2.legend()
    if kd2.size and np.all(kd2 > 0):
        ax2.set_yscale("log")  # Darcy k and k_KC may differ by decades
    starts = phase_starts(out)
    if starts:
        summary["phase_starts"] = starts
        for x in starts:
            for ax in (ax1, ax2):
                ax.axvline(x / t0, color="0.5", ls=":", lw=1)
    ax2.set_ylabel("k / D²" if diameter > 0 else "k (m²)")
    ax2.set_xlabel("t / t0  (t0 = h/U_b)")
    ax2.grid(alpha=0.3)
    save(fig, os.path.join(out, "porosity_permeability.png"))


def phase_costs(out, scene, summary):
    """Wall time per window in each phase and the participants' compute shares (history.csv;
    the coupler's first participant is coupling.first, else the one with role fluid)."""
    parts = scene.get("participant", [])
    first = scene.get("coupling", {}).get("first", "") or next(
        (p["name"] for p in parts if p.get("role") == "fluid"), "first")
    second = next((p["name"] for p in parts if p["name"] != first), "second")
    hist = os.path.join(out, "history.csv")
    if not os.path.exists(hist):
        return
    h = pc.read_csv_columns(hist)
    if "phase" not in h or "wall_s" not in h:
        return
    costs = {}
    for ph in sorted(set(int(v) for v in h["phase"])):
        sel = h["phase"] == ph
        wall = float(h["wall_s"][sel].sum())
        entry = {"windows": int(sel.sum()), "wall_s_per_window": wall / max(1, int(sel.sum()))}
        for key, name in (("compute_s_first", first), ("compute_s_second", second)):
            if key in h:
                entry[f"{name}_share"] = float(h[key][sel].sum()) / wall if wall > 0 else float("nan")
        costs[str(ph)] = entry
        print(f"porous_plots: phase {ph}: {entry['windows']} windows, {entry['wall_s_per_window']:.3g} s per window"
              + "".join(f", {n} {entry[n + '_share'] * 100:.0f}%" for n in (first, second) if n + "_share" in entry))
    summary["phase_costs"] = costs


def snapshot_before(snaps, t):
    """The last snapshot written at or before t (the first if none)."""
    best = snaps[0]
    for s in snaps:
        if pc.read_particles(s, ())["time"] <= t + 1e-12:
            best = s
    return best


def stress_plot(out, snaps, sigma_scale, levels, summary):
    # Before fracture: the last snapshot at or before the last phase start (the calibration's own
    # snapshot when the fracture phase calibrates s0), after: the last one.
    starts = phase_starts(out)
    first = snapshot_before(snaps, starts[-1]) if starts else snaps[0]
    sets = [("before fracture", first)] if first == snaps[-1] else [("before fracture", first), ("after", snaps[-1])]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    summary["stress"] = {}
    x_lo = np.inf
    for i, (label, path) in enumerate(sets):
        p = pc.read_particles(path, ("max_principal_stress",))
        s = p["max_principal_stress"] / sigma_scale
        entry = {"file": os.path.basename(path), "time": p["time"], "particles": int(s.size)}
        hist, edges = np.histogram(s, bins=max(10, min(80, s.size // 20)), density=True)
        ax1.plot(0.5 * (edges[1:] + edges[:-1]), hist, color=f"C{i}", label=f"{label} (t = {p['time']:.3g} s)")
        v = np.sort(s)
        x_lo = min(x_lo, pc.cdf_level(s, max(0.0, min(levels) - 0.02)))
        ax2.plot(v, np.arange(1, v.size + 1) / v.size, color=f"C{i}", label=label)
        for lev in levels:
            sf = pc.cdf_level(s, lev)
            entry[f"sigma_f_{lev:g}"] = sf
            ax2.axvline(sf, color=f"C{i}", ls=":", lw=1)
            ax2.annotate(f"{lev:g}", (sf, lev), color=f"C{i}", fontsize=8)
        summary["stress"][label] = entry
    ax1.set_xlabel("σ / (ρ_f U_b²)")
    ax1.set_ylabel("PDF")
    ax1.legend(fontsize=8)
    ax2.set_xlabel("σ / (ρ_f U_b²)")
    ax2.set_ylabel("CDF")
    ax2.set_ylim(min(levels) - 0.02, 1.0005)
    ax2.set_xlim(left=x_lo)
    ax2.legend(fontsize=8)
    for a in (ax1, ax2):
        a.grid(alpha=0.3)
    save(fig, os.path.join(out, "stress_pdf.png"))


def midplane_plot(out, fluid_file, particle_file, scene):
    panels = [x for x in (fluid_file, particle_file) if x]
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 3.4 * len(panels)), squeeze=False)
    row = 0
    length = scene.get("fluid", {}).get("length", [1.0, 1.0, 1.0])
    if fluid_file:
        f = pc.read_fluid(fluid_file)
        kz = f["u"].shape[0] // 2
        mag = np.sqrt(f["u"][kz] ** 2 + f["v"][kz] ** 2 + f["w"][kz] ** 2)
        im = axes[row, 0].imshow(mag, origin="lower", extent=[0, length[0], 0, length[1]], cmap="viridis")
        fig.colorbar(im, ax=axes[row, 0], label="|u| (m/s)")
        axes[row, 0].set_title(f"fluid |u|, mid z-plane, t = {f['time']:.3g} s")
        row += 1
    if particle_file:
        # Damage is where the cracks are, seldom in one slab: every particle projected along z,
        # the most damaged drawn last (on top).
        p = pc.read_particles(particle_file, ("position", "damage"))
        x, d = p["position"], p["damage"]
        order = np.argsort(d, kind="stable")
        sc = axes[row, 0].scatter(x[order, 0], x[order, 1], c=d[order], s=4, vmin=0, vmax=max(0.05, float(d.max())),
                                  cmap="inferno")
        fig.colorbar(sc, ax=axes[row, 0], label="damage")
        axes[row, 0].set_aspect("equal")
        if "fluid" in scene:  # the channel's frame, as the fluid panel
            axes[row, 0].set_xlim(0.0, length[0])
            axes[row, 0].set_ylim(0.0, length[1])
        axes[row, 0].set_title(f"particle damage projected along z (most damaged on top), t = {p['time']:.3g} s")
    fig.tight_layout()
    save(fig, os.path.join(out, "midplane.png"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--levels", type=float, nargs="+", default=[0.997, 0.999])
    a = ap.parse_args(argv)
    scene = pc.load_scene(a.out)
    u_b, h, rho, diameter, t0 = pc.scales(scene)
    fdir = pc.participant_dir(a.out, scene, "fsi-fluid")
    sdir = pc.participant_dir(a.out, scene, "fsi-solid")

    def metrics(d):
        path = os.path.join(d, "window_metrics.csv") if d else None
        return pc.read_window_metrics(path) if path and os.path.exists(path) else None

    fluid, solid = metrics(fdir), metrics(sdir)
    summary = {"t0": t0, "bulk_velocity": u_b, "height": h, "rho_f": rho, "diameter": diameter}
    made = []
    if fluid is not None or solid is not None:
        history_plot(a.out, fluid, solid, t0, diameter, summary)
        made.append("porosity_permeability.png")
    else:
        print("porous_plots: no window_metrics.csv: no history plot", file=sys.stderr)
    snaps = pc.particle_snapshots(sdir) if sdir else []
    if snaps:
        stress_plot(a.out, snaps, rho * u_b**2, a.levels, summary)
        made.append("stress_pdf.png")
    fsnaps = pc.fluid_snapshots(fdir) if fdir else []
    if snaps or fsnaps:
        midplane_plot(a.out, fsnaps[-1] if fsnaps else None, snaps[-1] if snaps else None, scene)
        made.append("midplane.png")
    phase_costs(a.out, scene, summary)
    summary["plots"] = made
    write_json_atomic(os.path.join(a.out, "porous_summary.json"), summary)
    print("porous_plots: wrote " + ", ".join(made + ["porous_summary.json"]) + f" in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
