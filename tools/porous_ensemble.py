#!/usr/bin/python3
"""Ensemble of porous-channel runs: seeds × porosity × G0, then mean ± standard deviation.

usage: porous_ensemble.py SCENE --out DIR [--seeds 1 2 3] [--porosity 0.6 0.7]
                          (--g0 1 10 | --exceedance 0.001 0.003) [--jobs N] [--shape-index 0] [--set KEY=VALUE ...] [--bin BIN]
                          [--aggregate-only] [--runner CMD]

Each case runs `tools/fsi_run.py SCENE --bin BIN --out DIR/<case> --force` with
  --set solid.shape[I].seed=S  --set solid.shape[I].porosity=P  --set solid.fracture_energy=G
(I = --shape-index, the [[solid.shape]] entry of the porous medium; the bracket form is
understood by the scene override parser, common/src/config.cpp) plus every --set given here.
--exceedance replaces --g0 for scenes that calibrate G0 from the stretches at the fracture
phase's start (the seed's two G0 cases are exceedances 0.1% and 0.3%): each case rewrites that
phase's "PARTICIPANT.calibrate_exceedance=..." setting (--set schedule[J].settings=[...]); case
directories are then p<P>_e<E>_s<S>.
--jobs N runs N cases at once (default: as many as fit the cores, each case's ranks counted
from the scene's [[participant]] ranks); cases are independent, so the order does not matter.
A case's log is DIR/<case>.log; a failed case is reported and left out of the statistics.

Then for every (porosity, G0) the seeds' window_metrics.csv (fluid and solid, tools/
porous_common.py) are interpolated onto the first seed's t and written as mean and standard
deviation (ddof = 1; 0 with one seed) to DIR/ensemble_p<P>_g<G>.csv, and porosity and k/D²
against t/t0 with ±1 σ bands to DIR/ensemble.png. --aggregate-only skips the runs.
--runner replaces "/usr/bin/python3 tools/fsi_run.py" (tests use a stand-in).
"""
import argparse
import itertools
import json
import os
import shlex
import subprocess
import sys
import time
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import porous_common as pc  # noqa: E402


def case_tag(g):
    """g = ("g", G0 in J/m²) or ("e", a calibration exceedance)."""
    return f"{g[0]}{g[1]:g}"


def case_name(p, g, s):
    return f"p{p:g}_{case_tag(g)}_s{s}"


def exceedance_override(scene_path, e):
    """--set for the phase whose settings calibrate s0, with the exceedance replaced by e."""
    with open(scene_path, "rb") as f:
        scene = tomllib.load(f)
    for j, phase in enumerate(scene.get("schedule", [])):
        settings = list(phase.get("settings", []))
        if any(".calibrate_exceedance=" in x for x in settings):
            new = [x.split("=")[0] + f"={e!r}" if ".calibrate_exceedance=" in x else x for x in settings]
            return f"schedule[{j}].settings=" + json.dumps(new)
    raise SystemExit(f"porous_ensemble: {scene_path}: no [[schedule]] phase sets calibrate_exceedance; "
                     "--exceedance needs one (or use --g0)")


def case_overrides(p, g, s, shape_index, extra, scene_path=None):
    material = (f"solid.fracture_energy={g[1]!r}" if g[0] == "g" else exceedance_override(scene_path, g[1]))
    return [f"solid.shape[{shape_index}].seed={s}", f"solid.shape[{shape_index}].porosity={p!r}",
            material] + list(extra)


def scene_ranks(scene_path):
    with open(scene_path, "rb") as f:
        scene = tomllib.load(f)
    parts = scene.get("participant", [])
    return max(1, sum(int(p.get("ranks", 1)) for p in parts)) if parts else 1


def run_cases(a, cases):
    runner = shlex.split(a.runner) if a.runner else ["/usr/bin/python3", os.path.join(HERE, "fsi_run.py")]
    jobs = a.jobs or max(1, (os.cpu_count() or 1) // scene_ranks(a.scene))
    pending, running, failed = list(cases), [], []
    while pending or running:
        while pending and len(running) < jobs:
            p, g, s = pending.pop(0)
            name = case_name(p, g, s)
            cmd = runner + [a.scene, "--out", os.path.join(a.out, name), "--force"]
            if a.bin:
                cmd += ["--bin", a.bin]
            for o in case_overrides(p, g, s, a.shape_index, a.set, a.scene):
                cmd += ["--set", o]
            log = open(os.path.join(a.out, name + ".log"), "w")
            print("porous_ensemble: " + " ".join(shlex.quote(c) for c in cmd), flush=True)
            running.append((name, subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT), log))
        time.sleep(0.05)
        for item in list(running):
            name, proc, log = item
            if proc.poll() is None:
                continue
            log.close()
            running.remove(item)
            if proc.returncode != 0:
                failed.append(name)
                print(f"porous_ensemble: case {name} failed (exit {proc.returncode}, see {name}.log)", file=sys.stderr)
    return failed


def case_series(run_dir):
    """{column: array} of the fluid and solid window metrics on the solid's (or fluid's) t."""
    scene = pc.load_scene(run_dir)
    series = {}
    t_ref = None
    for program in ("fsi-solid", "fsi-fluid"):
        d = pc.participant_dir(run_dir, scene, program)
        path = os.path.join(d, "window_metrics.csv") if d else None
        if not path or not os.path.exists(path):
            continue
        cols = pc.read_window_metrics(path)
        if t_ref is None:
            t_ref = cols["t"]
        for k, v in cols.items():
            if k != "t" and k not in series:
                series[k] = np.interp(t_ref, cols["t"], v)
    if t_ref is None:
        raise FileNotFoundError(f"{run_dir}: no window_metrics.csv")
    return t_ref, series, scene


def aggregate(runs):
    """Mean and standard deviation over runs [(t, series)] on the first run's t."""
    t = runs[0][0]
    keys = sorted(set.intersection(*[set(s) for _, s in runs]))
    out = {"t": t}
    for k in keys:
        stack = np.array([np.interp(t, tr, s[k]) for tr, s in runs])
        out[k + "_mean"] = stack.mean(axis=0)
        out[k + "_std"] = stack.std(axis=0, ddof=1) if len(runs) > 1 else np.zeros_like(t)
    out["seeds"] = np.full_like(t, float(len(runs)))
    return out


def write_csv(path, cols):
    names = list(cols)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*[cols[n] for n in names]):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--out", required=True)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1])
    ap.add_argument("--porosity", type=float, nargs="+", required=True)
    axis = ap.add_mutually_exclusive_group(required=True)
    axis.add_argument("--g0", type=float, nargs="+", help="fracture energies G0 (J/m²)")
    axis.add_argument("--exceedance", type=float, nargs="+", help="calibration exceedances (instead of --g0)")
    ap.add_argument("--jobs", type=int, default=0)
    ap.add_argument("--shape-index", type=int, default=0)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--bin", help="build/release/bin (passed to fsi_run.py)")
    ap.add_argument("--runner")
    ap.add_argument("--aggregate-only", action="store_true")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    materials = [("g", g) for g in a.g0] if a.g0 else [("e", e) for e in a.exceedance]
    cases = list(itertools.product(a.porosity, materials, a.seeds))
    failed = [] if a.aggregate_only else run_cases(a, cases)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    written = 0
    for ci, (p, g) in enumerate(itertools.product(a.porosity, materials)):
        runs, t0, diameter = [], 1.0, 0.0
        for s in a.seeds:
            name = case_name(p, g, s)
            if name in failed:
                continue
            try:
                t, series, scene = case_series(os.path.join(a.out, name))
            except (FileNotFoundError, KeyError, ValueError) as e:
                print(f"porous_ensemble: {name}: {e}", file=sys.stderr)
                continue
            _, _, _, diameter, t0 = pc.scales(scene)
            runs.append((t, series))
        if not runs:
            continue
        agg = aggregate(runs)
        write_csv(os.path.join(a.out, f"ensemble_p{p:g}_{case_tag(g)}.csv"), agg)
        written += 1
        what = f"G0 = {g[1]:g}" if g[0] == "g" else f"exceedance {g[1]:g}"
        label = f"φ = {p:g}, {what} ({len(runs)} seeds)"
        x = agg["t"] / t0
        for ax, key, scale in ((ax1, "porosity", 1.0), (ax2, "permeability", diameter**2 if diameter > 0 else 1.0)):
            if key + "_mean" in agg:
                m, sd = agg[key + "_mean"] / scale, agg[key + "_std"] / scale
                ax.plot(x, m, color=f"C{ci}", label=label)
                ax.fill_between(x, m - sd, m + sd, color=f"C{ci}", alpha=0.25)
    ax1.set_ylabel("porosity")
    ax2.set_ylabel("k / D²")
    ax2.set_xlabel("t / t0")
    ax1.legend(fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    tmp = os.path.join(a.out, "ensemble.tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, os.path.join(a.out, "ensemble.png"))
    print(f"porous_ensemble: {written} case(s) aggregated in {a.out}" + (f"; failed: {', '.join(failed)}" if failed else ""))
    return 1 if failed or written == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
