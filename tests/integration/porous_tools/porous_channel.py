#!/usr/bin/python3
"""The demo scene (configs/porous_channel.toml: two-way FSI through a random porous block
anchored to the channel floor) reduced to a 32 × 16 × 16 grid and 20 windows (rigid 5, elastic 5,
fracture 10), the whole chain:
- the generated medium: porosity of the first window = 1 − N_alive Δ_s³ / V_box exactly
  (N_alive = particles in the box minus the loose ones removed at the start) and within 0.01 of
  the target (the generator's own tolerance, plus what the loose removal took);
- the channel: flow rate = U_b h² (the inflow, mass conservation), Δp > 0, k finite and > 0 in
  the rigid phase; momentum in the rigid phase: the IBM force on the medium equals Δp S within
  10% (the rest is the channel walls' shear over the planes' span);
- the phases switch at their start times (history.csv phase column); in the rigid phase the solid
  is not stepped (no broken bonds, zero displacement) and its unchanged markers are not resent
  (coupling.skip_unchanged: at least the solid's answer and the coupler's copy to the fluid in
  each of the 5 rigid windows);
- fracture at a low s0 (calibrated at exceedance 0.05): bonds break, the porosity rises, fragments
  are removed and counted, the calibration is written;
- particle snapshots every output.fields_every windows; the written stress tensor's largest
  eigenvalue equals the written max_principal_stress;
- a restart from the checkpoint after window 15 (in the fracture phase) ends bit for bit like the
  uninterrupted run (every window metric; the quasi-static variant's pass count may include the
  restarted solver's one preconditioner-setup pass);
- tools/porous_plots.py makes its plots and the Kozeny–Carman comparison from the run.
With --quasi-static the solid is solid.dynamics = "quasi-static" (issue 8): besides the above,
the mechanisms removed at the start (solid/include/fsi/solid/mechanisms.hpp) are counted in
particles_removed and the porosity, and every window's solve converged (qs_residual_max within
solid.quasi_static.tolerance; an unconverged window stops the run).
usage: porous_channel.py --root SRC --bin BIN --work DIR [--quasi-static]"""
import csv
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools"))
from fsi_testlib import Report, Runner, args  # noqa: E402
import numpy as np  # noqa: E402
import porous_common as pc  # noqa: E402

mode = next((m for m in ("--quasi-static", "--qs-elastic") if m in sys.argv), "")
if mode:
    sys.argv.remove(mode)
quasi_static, qs_elastic = mode == "--quasi-static", mode == "--qs-elastic"
a = args()
r = Runner(a.root, a.bin, a.work)
suffix = "_" + mode[2:].replace("-", "_") if mode else ""  # _quasi_static, _qs_elastic
rep = Report("porous_channel_reduced" + suffix, os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/porous_channel.toml")
ds = 6.25e-3  # m, Δ_s = Δ
sets = ["fluid.grid=[32,16,16]", f"solid.spacing={ds}", "fluid.diffusion=implicit", "fluid.dt=0.01", "coupling.window=0.01",
        "run.end_time=0.2", "schedule[1].start=0.05", "schedule[2].start=0.1",
        "schedule[2].settings=[\"solid.breaking=true\", \"solid.calibrate_exceedance=0.05\"]",
        "output.fields_every=10", "checkpoint.every=15", "checkpoint.on_stop=false", "solid.shape[1].min=[0.025,-0.01875,0.0]"]
if quasi_static or qs_elastic:
    # E = 1e9 (the seed's): at the demo's 1e7 the first elastic window's equilibrium moves the
    # block by ~2 Δ_s at once, and the window-mean velocity sent to the fluid (~1.4 m/s against
    # U_b = 0.1 m/s) makes the serial-explicit coupling diverge (bench/RESULTS.md, qsmech).
    # mechanism_ratio = 0.01: at the default 1e-3 the re-equilibration after the first fracture
    # window's breaking (exceedance 0.05, every bond beyond s0 at once) stalls on the weakly held
    # particles it leaves (measured; 0.01 removes them and the cascade runs to its end).
    sets += ["solid.youngs_modulus=1e9", "solid.quasi_static.tolerance=1e-6", "solid.quasi_static.mechanism_ratio=0.01"]
if quasi_static:
    sets += ['solid.dynamics="quasi-static"']
if qs_elastic:
    # The seed's damping (configs/seed/), quasi-static elastic windows, dynamic fracture.
    sets += ["solid.damping=13000",
             'schedule[1].settings=["fluid.frozen_markers=false", "solid.frozen=false", "solid.breaking=false", '
             '"solid.dynamics=quasi-static"]',
             'schedule[2].settings=["solid.breaking=true", "solid.calibrate_exceedance=0.05", "solid.dynamics=dynamic"]']
rc, text, _, out, secs = r.run(scene, "run", sets)
if rc != 0:
    print(text[-3000:])
rep.check("exit_code", rc, 0, 0, "equal")
rep.value("run_seconds", secs)
h = pc.read_csv_columns(os.path.join(out, "history.csv"))
so = pc.read_window_metrics(os.path.join(out, "solid", "window_metrics.csv"))
fl = pc.read_window_metrics(os.path.join(out, "fluid", "window_metrics.csv"))
so, fl = ({k: v[so["t"] > 0] for k, v in so.items()}, {k: v[fl["t"] > 0] for k, v in fl.items()})
# The medium.
n = int(re.search(r"fsi-solid: coupled, (\d+) particles", text).group(1))
m = re.search(r"fsi-solid: (\d+) particles not connected to a clamp removed", text)
loose = int(m.group(1)) if m else 0
m = re.search(r"fsi-solid: quasi-static: (\d+) mechanism particles removed at the start", text)
mech = int(m.group(1)) if m else 0
if quasi_static or qs_elastic:
    rep.value("mechanism_particles_start", mech)
    solved = so["qs_passes"] > 0  # (0 passes: a skipped solve, or a dynamic window)
    rep.check("qs_every_window_converged", float(so["qs_residual"][solved].max()), 1e-6, 0, "at_most")
    rep.value("qs_passes_total", float(so["qs_passes"].sum()))
    rep.value("mechanism_particles_after_start", float(so["mechanism_particles_window"].sum()))
    loose += mech  # both eroded at the start
if qs_elastic:
    elastic = (h["t0"] >= 0.05 - 1e-12) & (h["t1"] <= 0.1 + 1e-12)
    fracture = h["t0"] >= 0.1 - 1e-12
    sel = (so["t"] > 0.05 + 1e-12) & (so["t"] <= 0.1 + 1e-12)  # the solid's rows of the elastic windows
    rep.check("qs_elastic_windows_solved", int(all(so["qs_passes"][sel] > 0)), 1, 0, "equal")
    rep.check("qs_elastic_one_substep", float(h["substeps_second"][elastic].max()), 1, 0, "equal")
    rep.check("dynamic_fracture_no_qs_passes", float(so["qs_passes"][so["t"] > 0.1 + 1e-12].max()), 0, 0, "equal")
    rep.check("dynamic_fracture_subcycled", float(h["substeps_second"][fracture].min()), 100, 0, "at_least")
box = 0.075 * 0.1 * 0.1
ghost = int(round(0.075 / ds)) * 3 * int(round(0.1 / ds))  # the clamped layer, 3 Δ_s below the floor
rep.check("porosity_first", float(so["porosity"][0]), 1 - (n - ghost - loose) * ds**3 / box, 1e-12, "abs")
rep.check("porosity_on_target", float(so["porosity"][0]), 0.65, 0.01 + loose * ds**3 / box, "abs")
rep.check("removed_at_start_counted", float(so["particles_removed"][0]), loose, 0, "equal")
# The channel in the rigid phase.
rigid = h["t1"] <= 0.05 + 1e-12
rep.check("flow_rate", float(h["fluid.channel_flow_rate"][rigid][-1]), 0.1 * 0.1 * 0.1, 1e-9, "rel")
k_rigid = h["fluid.permeability"][rigid]
rep.check("permeability_rigid_positive", int(all(k_rigid > 0) and all(k_rigid == k_rigid)), 1, 0, "equal")
dp_s = float(h["fluid.channel_pressure_drop"][rigid][-1]) * 0.1 * 0.1
rep.check("rigid_ibm_force_vs_dp_s", float(h["fluid.ibm_force_x"][rigid][-1]), dp_s, 0.10, "rel")
rep.value("permeability_rigid_d2", float(h["fluid.permeability_d2"][rigid][-1]))
# Phases.
phase = h["phase"]
rep.check("phases_switch", int(list(phase[h["t1"] <= 0.05 + 1e-12]) == [0] * 5 and
                               all(phase[(h["t0"] >= 0.05 - 1e-12) & (h["t1"] <= 0.1 + 1e-12)] == 1) and
                               all(phase[h["t0"] >= 0.1 - 1e-12] == 2)), 1, 0, "equal")
rep.check("rigid_not_stepped", float(h["solid.broken_bonds"][rigid].max()), 0, 0, "equal")
# No solid work in the rigid phase: the frozen solid reuses its markers (solid.markers_recomputed
# = 0 in every rigid window), while every moving window recomputes them.
rep.check("rigid_markers_not_recomputed", float(h["solid.markers_recomputed"][rigid].max()), 0, 0, "equal")
rep.check("moving_markers_recomputed", float(h["solid.markers_recomputed"][~rigid].min()), 1, 0, "equal")
skipped = re.search(r"not resent \(unchanged, (\d+) transfers\)", text)  # the coupler's time breakdown
rep.check("rigid_markers_not_resent", int(skipped.group(1)) if skipped else -1, 2 * 5, 0, "at_least")
# Fracture.
cal = json.load(open(os.path.join(out, "solid", "calibration.json")))
rep.check("calibration_exceedance", cal["exceedance"], 0.05, 0, "equal")
rep.check("bonds_break", float(so["broken_bonds"][-1]), 1, 0, "at_least")
rep.check("porosity_rises", float(so["porosity"][-1]) - float(so["porosity"][0]), 1e-9, 0, "at_least")
rep.value("broken_bonds_last", float(so["broken_bonds"][-1]))
rep.value("porosity_last", float(so["porosity"][-1]))
rep.value("particles_removed_last", float(so["particles_removed"][-1]))
# Particle snapshots every 10 windows (output.fields_every) besides the calibration's and the
# end's; the stress tensor's largest eigenvalue is the max_principal_stress written beside it.
snaps = pc.particle_snapshots(os.path.join(out, "solid"))
times = sorted(pc.read_particles(f, ())["time"] for f in snaps)
rep.check("particle_snapshot_times", int(len(times) == 3 and abs(times[0] - 0.1) < 1e-9 and abs(times[1] - 0.1) < 1e-9
                                         and abs(times[2] - 0.2) < 1e-9), 1, 0, "equal")
parts = ["stress_" + c for c in ("xx", "yy", "zz", "xy", "xz", "yz")]
last = pc.read_particles(snaps[-1], tuple(parts) + ("max_principal_stress",))
sig = np.zeros((last["stress_xx"].size, 3, 3))
for (i, j), name in zip(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)), parts):
    sig[:, i, j] = sig[:, j, i] = last[name]
eig_max = np.linalg.eigvalsh(sig)[:, -1]
scale = float(np.abs(eig_max).max())
rep.check("max_principal_is_tensor_eigenvalue", float(np.abs(eig_max - last["max_principal_stress"]).max()) / scale,
          0.0, 1e-9, "abs")
# Restart in the fracture phase.
rc2, text2, _, out2, _ = r.run(scene, "restarted", sets, restart=out)
if rc2 != 0:
    print(text2[-3000:])
rep.check("restart_exit_code", rc2, 0, 0, "equal")
rep.check("restart_from_window_15", int("(window 15)" in text2), 1, 0, "equal")
# Every column bit for bit, except the quasi-static solve's cost: a restarted solver rebuilds its
# preconditioner, and the two-level one counts its assembly as one bond pass (qs_passes).
COST = ("qs_passes",)
for part in ("fluid", "solid"):
    with open(os.path.join(out, part, "window_metrics.csv")) as f1, open(os.path.join(out2, part, "window_metrics.csv")) as f2:
        t1, t2 = list(csv.reader(f1)), list(csv.reader(f2))
    keep = [i for i, name in enumerate(t1[0]) if name not in COST] if t1 else []
    same = rc2 == 0 and len(t1) == len(t2) and t1[:1] == t2[:1] and all(
        [a[i] for i in keep] == [b[i] for i in keep] for a, b in zip(t1, t2))
    rep.check(f"restart_{part}_window_metrics_identical", int(same), 1, 0, "equal")
    cost = [i for i, name in enumerate(t1[0]) if name in COST] if t1 else []
    if cost and same:  # at most the one setup pass more, in the restarted window only
        extra = [int(float(b[i]) - float(a[i])) for a, b in zip(t1[1:], t2[1:]) for i in cost]
        rep.check(f"restart_{part}_extra_passes", int(all(e in (0, 1) for e in extra) and sum(extra) <= 1), 1, 0,
                  "equal")
# Plots and the Kozeny–Carman comparison.
p = subprocess.run(["/usr/bin/python3", os.path.join(a.root, "tools", "porous_plots.py"), out], capture_output=True,
                   text=True)
if p.returncode != 0:
    print(p.stdout, p.stderr)
pngs = [f for f in ("porosity_permeability.png", "stress_pdf.png", "midplane.png") if os.path.exists(os.path.join(out, f))]
rep.check("plots", len(pngs), 3, 0, "equal")
summary = json.load(open(os.path.join(out, "porous_summary.json")))
rep.check("kozeny_carman_reported", int(summary.get("kozeny_carman_rigid", 0) > 0), 1, 0, "equal")
rep.value("permeability_over_kozeny_carman_rigid", summary.get("permeability_over_kozeny_carman_rigid"))
sys.exit(rep.finish())
