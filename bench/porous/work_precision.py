#!/usr/bin/python3
"""Work-precision of the porous-channel demo (issue 10): each variant of configs/porous_channel.toml
run end to end, one after another, and its cost and outputs printed as benchmark figures
(`name: value unit`, the medians of which ./fsi bench takes over its repeats):

    wp_VARIANT_wall_seconds       the whole ./fsi run (s, wall clock)
    wp_VARIANT_cpu_seconds        CPU time of all its processes (s)
    wp_VARIANT_s_per_window_P     median wall time of a window in phase P (rigid, elastic, fracture)
    wp_VARIANT_solid_share_P      the solid's share of the coupler's compute time in phase P
    wp_VARIANT_permeability_rigid k = Q L μ/(S Δp) at the end of the rigid phase (m^2)
    wp_VARIANT_sigma_f_before/after, _broken_bonds, _mean_damage (runs with a fracture phase)

The outputs are deterministic (the same in every repeat); the times are what the repeats vary.
Variants (VARIANTS below; the first word of each is its label):
- default: the demo as shipped (64 × 32 × 32, explicit diffusion, four 1.25 ms fluid steps per 5 ms
  window, dynamic solid, on two ranks, the rigid phase until the permeability is steady, the
  elastic phase until the block-region porosity is, since 2026-12-23);
- implicit: Crank–Nicolson diffusion, one 5 ms fluid step per window (the demo's default before
  2026-12-21 late evening; "default" in the RESULTS blocks before then);
- grid48: 48 × 24 × 24 (Δ = Δ_s = 4.17 mm), the whole run;
- rigid64/96/128: the rigid phase only, its first 0.3 s (t0 = 1 s) at Δt = 2.5 ms on 64 × 32 × 32,
  96 × 48 × 48, 128 × 64 × 64, implicit diffusion: the permeability's grid convergence at equal
  time (a transient k, too short for the steady end);
- e9_dynamic / e9_qs_elastic: implicit diffusion, the seed's material (E = 1e9, damping 13 000 1/s) on a shortened
  schedule (rigid 0–0.3 s, elastic 0.3–0.35 s, fracture 0.35–0.4 s) with the dynamic solid, and
  with the quasi-static solid in the elastic phase and the dynamic one in the fracture phase.
The 128 × 64 × 64 full run (~50 min since the elastic phase ends when settled) is not repeated
here: `work_precision.py --only grid128`. Nor are the seed scene's variants (SEED_VARIANTS,
configs/seed/seed_phi065_exc001.toml on a shortened schedule: rigid 0–0.5 s, elastic 0.5–0.55 s,
fracture 0.55–0.6 s, 25 windows each of the moving phases; its full schedule is ~31 h here):
seed128 (the seed as shipped: 128 × 64 × 64, explicit diffusion with adaptive steps, 7 per 2 ms
window, dynamic solid), seed128_implicit (Crank–Nicolson, one 2 ms step per window: the seed's
default until 2026-12-23) and seed64 (64 × 32 × 32, D/Δ = 3.2, Crank–Nicolson):
`work_precision.py --only seed128 seed128_implicit seed64` (~25 min).

usage: work_precision.py ROOT BIN WORK [--only LABEL ...] [--keep]"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools"))
import porous_common as pc  # noqa: E402

IMPLICIT = ["fluid.diffusion=implicit", "fluid.dt=0.005"]  # the rows recorded before the default changed
RIGID = ["run.end_time=0.3", "fluid.diffusion=implicit", "fluid.dt=0.0025", "coupling.window=0.0025"]
SHORT_E9 = IMPLICIT + ["run.end_time=0.4", "schedule[1].start=0.3", "schedule[2].start=0.35", "output.fields_every=0",
            "checkpoint.every=0", "solid.youngs_modulus=1e9", "solid.damping=13000"]
QS_ELASTIC = ['schedule[1].settings=["fluid.frozen_markers=false", "solid.frozen=false", "solid.breaking=false", '
              '"solid.dynamics=quasi-static"]',
              'schedule[2].settings=["solid.breaking=true", "solid.calibrate_exceedance=0.001", '
              '"solid.dynamics=dynamic"]']


def grid(n, ghost_y):
    """The demo on an n × n/2 × n/2 grid with Δ_s = Δ and its 3 Δ_s ghost layer."""
    return [f"fluid.grid=[{n},{n // 2},{n // 2}]", f"solid.spacing={0.2 / n:.6g}",
            f"solid.shape[1].min=[0.025,{ghost_y},0.0]"]


VARIANTS = {
    "default": [],
    "implicit": IMPLICIT,
    "grid48": grid(48, -0.0125),
    "rigid64": RIGID,
    "rigid96": RIGID + grid(96, -0.00625),
    "rigid128": RIGID + grid(128, -0.0046875),
    "e9_dynamic": SHORT_E9,
    "e9_qs_elastic": SHORT_E9 + QS_ELASTIC,
}
EXTRA = {"grid128": IMPLICIT + grid(128, -0.0046875) + ["output.fields_every=100"]}
SEED_CONFIG = os.path.join("configs", "seed", "seed_phi065_exc001.toml")
SHORT_SEED = ["run.end_time=0.6", "schedule[1].start=0.5", "schedule[2].start=0.55", "output.fields_every=0",
              "checkpoint.every=0"]
SEED_CN = ["fluid.diffusion=implicit", "fluid.dt=0.002"]
SEED_VARIANTS = {
    "seed128": SHORT_SEED,
    "seed128_implicit": SHORT_SEED + SEED_CN,
    "seed64": SHORT_SEED + SEED_CN + ["fluid.grid=[64,32,32]", "solid.spacing=0.003125",
                                      "solid.shape[1].min=[0.025,-0.009375,0.0]"],
}
PHASES = {0: "rigid", 1: "elastic", 2: "fracture"}


def run_variant(label, sets, root, bin_dir, work):
    out = os.path.join(work, label)
    config = SEED_CONFIG if label in SEED_VARIANTS else os.path.join("configs", "porous_channel.toml")
    cmd = [sys.executable, os.path.join(root, "tools", "fsi_run.py"), "--bin", bin_dir,
           os.path.join(root, config), "--out", out, "--force"]
    for s in sets:
        cmd += ["--set", s]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.stderr.write(p.stdout[-3000:] + p.stderr[-3000:])
        raise SystemExit(f"work_precision: variant {label} failed (exit {p.returncode})")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    q = subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "porous_plots.py"), out],
                       capture_output=True, text=True)
    if q.returncode != 0:
        sys.stderr.write(q.stdout[-2000:] + q.stderr[-2000:])
        raise SystemExit(f"work_precision: porous_plots.py failed on {label}")
    return out, wall, cpu


def figures(label, out, wall, cpu):
    """The variant's figures as (name, value, unit)."""
    fig = [(f"wp_{label}_wall_seconds", wall, "s"), (f"wp_{label}_cpu_seconds", cpu, "s")]
    h = pc.read_csv_columns(os.path.join(out, "history.csv"))
    for p, name in PHASES.items():
        sel = h["phase"] == p
        if not sel.any():
            continue
        fig.append((f"wp_{label}_s_per_window_{name}", statistics.median(h["wall_s"][sel]), "s"))
        # the demo lists the fluid first, the solid second
        solid, fluid = h["compute_s_second"][sel].sum(), h["compute_s_first"][sel].sum()
        fig.append((f"wp_{label}_solid_share_{name}", solid / max(solid + fluid, 1e-300), "fraction"))
    with open(os.path.join(out, "porous_summary.json")) as f:
        s = json.load(f)
    fig.append((f"wp_{label}_permeability_rigid", s["permeability_rigid"], "m^2"))
    if h["phase"].max() >= 2:
        st = s.get("stress", {})
        fig.append((f"wp_{label}_sigma_f_before", st["before fracture"]["sigma_f_0.997"], "rho_f*U_b^2"))
        fig.append((f"wp_{label}_sigma_f_after", st["after"]["sigma_f_0.997"], "rho_f*U_b^2"))
        fig.append((f"wp_{label}_broken_bonds", s["broken_bonds_last"], "bonds"))
        so = pc.read_window_metrics(os.path.join(out, "solid", "window_metrics.csv"))
        fig.append((f"wp_{label}_mean_damage", float(so["mean_damage"][-1]), "fraction"))
        fig.append((f"wp_{label}_porosity_last", float(so["porosity"][-1]), "fraction"))
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root")
    ap.add_argument("bin")
    ap.add_argument("work")
    ap.add_argument("--only", nargs="+", default=None, help=f"labels: {', '.join(list(VARIANTS) + list(EXTRA) + list(SEED_VARIANTS))}")
    ap.add_argument("--keep", action="store_true", help="keep the run directories (for plot_work_precision.py)")
    a = ap.parse_args()
    table = dict(VARIANTS, **EXTRA, **SEED_VARIANTS)
    labels = a.only or list(VARIANTS)
    for label in labels:
        if label not in table:
            raise SystemExit(f"work_precision: unknown variant '{label}' (known: {', '.join(table)})")
    os.makedirs(a.work, exist_ok=True)
    for label in labels:
        out, wall, cpu = run_variant(label, table[label], a.root, a.bin, a.work)
        for name, value, unit in figures(label, out, wall, cpu):
            print(f"{name}: {value:.6g} {unit}", flush=True)
        if not a.keep:
            shutil.rmtree(out, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
