#!/usr/bin/python3
"""The porous results chain in a real coupled run (one-way coupling until the immersed boundary
lands): the start-up channel of coupled_startup_free_block.toml with its cube replaced by a
porous medium (--set solid.shape[0].kind=porous: the bracket override), [fluid.channel] planes,
and a schedule whose second phase turns breaking on and calibrates s0 at exceedance 0.01.
Checks against exact references:
- fluid: Δp between the planes = G (x_down − x_up) of the cell-centre planes (periodic channel,
  no obstacle felt yet: the periodic pressure part is ~0), permeability finite and positive;
- solid: porosity of the first window = 1 − N Δ_s³ / V_box (N particles) and within 0.01 of the
  target; critical_stretch switches to the calibrated s0 at the phase start; calibration.json
  and the pre-fracture particle snapshot written; G0 = 6Eδ s0²/5;
- tools/porous_calibrate.py on the run's pre-fracture snapshot gives the in-run s0;
- a restart from the checkpoint after window 7 (in the fracture phase) ends bit for bit like the
  uninterrupted run (the restart keeps the calibrated s0 instead of recalibrating), and its
  window_metrics.csv files (earlier rows copied, then its own) equal the uninterrupted run's;
- tools/porous_plots.py makes its plots from the run.
usage: coupled_chain.py --root SRC --bin BIN --work DIR"""
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools"))
from fsi_testlib import Report, Runner, args, check_reported_metrics  # noqa: E402
import porous_common as pc  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("porous_coupled_chain", os.path.join(a.work, "metrics.json"))
with open(r.scene("configs/verification/coupled_startup_free_block.toml")) as f:
    base = f.read()
base = base.replace('metric = "solid.markers_loaded"\nreference = 152', 'metric = "solid.t_final"\nreference = 0.4')
base += ('\n[fluid.channel]\nx_upstream = 0.2\nx_downstream = 0.8\nmedium_length = 0.3\ngrain_diameter = 0.1\n'
         '\n[[schedule]]\nstart = 0.0\nname = "elastic"\nsettings = ["solid.breaking=false"]\n'
         '\n[[schedule]]\nstart = 0.25\nname = "fracture"\n'
         'settings = ["solid.breaking=true", "solid.calibrate_exceedance=0.01"]\n')
scene = os.path.join(a.work, "chain.toml")
with open(scene, "w") as f:
    f.write(base)
sets = ["run.end_time=0.4", "solid.spacing=0.025", "solid.shape[0].kind=porous", "solid.shape[0].diameter=0.1",
        "solid.shape[0].porosity=0.5", "solid.shape[0].seed=4"]
# A checkpoint after window 7 (t = 7 × 0.05 s, in the fracture phase) to restart from below.
rc, text, m, out, secs = r.run(scene, "chain", sets + ["checkpoint.every=7"])
if rc != 0:
    print(text[-3000:])
rep.check("exit_code", rc, 0, 0, "equal")
rep.value("run_seconds", secs)
fl = pc.read_window_metrics(os.path.join(out, "fluid", "window_metrics.csv"))
so = pc.read_window_metrics(os.path.join(out, "solid", "window_metrics.csv"))
h, G = 1.0 / 16, 1.2
dx = (int(0.8 / h) + 0.5) * h - (int(0.2 / h) + 0.5) * h
rep.check("pressure_drop_last", float(fl["channel_pressure_drop"][-1]), G * dx, 1e-6, "rel")
# The rows: t = 0 (the coupler's initial exchange; no flow yet, so k is NaN) and the 8 windows.
rep.check("windows", int((fl["t"] > 0).sum()), 8, 0, "equal")
rep.check("permeability_positive", int(all(v > 0 for v in fl["permeability"][fl["t"] > 0])), 1, 0, "equal")
n = int(re.search(r"fsi-solid: coupled, (\d+) particles", text).group(1))
v_box = 0.3 * 0.3 * 0.3
rep.check("porosity_first", float(so["porosity"][0]), 1 - n * 0.025**3 / v_box, 1e-12, "abs")
rep.check("porosity_on_target", float(so["porosity"][0]), 0.5, 0.01, "abs")
cal = json.load(open(os.path.join(out, "solid", "calibration.json")))
s0 = cal["critical_stretch"]
rep.check("calibrated_s0_positive", int(s0 > 0), 1, 0, "equal")
rep.check("fracture_energy", cal["fracture_energy"], 6 * 1e6 * 0.075 * s0**2 / 5, 1e-12, "rel")
before = so["critical_stretch"][so["t"] <= 0.25 + 1e-12]
after = so["critical_stretch"][so["t"] > 0.25 + 1e-12]
rep.check("s0_before_is_the_scene_s0", int(all(before != s0)), 1, 0, "equal")
rep.check("s0_after_is_calibrated", int(all(after == s0)), 1, 0, "equal")
# the channel, medium and calibration metrics are the ones ./fsi run validates against
check_reported_metrics(rep, "chain", out, m, os.path.join(a.root, "tools"))
rep.check("metrics_calibrated_s0", (m or {}).get("values", {}).get("solid.calibrated_s0", -1), s0, 0, "equal")
rep.check("snapshots", len(pc.particle_snapshots(os.path.join(out, "solid"))), 2, 0, "equal")
rep.value("broken_bonds_last", float(so["broken_bonds"][-1]))
rep.value("permeability_last", float(fl["permeability"][-1]))
p = subprocess.run(["/usr/bin/python3", os.path.join(a.root, "tools", "porous_plots.py"), out], capture_output=True,
                   text=True)
if p.returncode != 0:
    print(p.stdout, p.stderr)
rep.check("plots", int(p.returncode == 0 and os.path.exists(os.path.join(out, "stress_pdf.png"))), 1, 0, "equal")
tool = subprocess.run(["/usr/bin/python3", os.path.join(a.root, "tools", "porous_calibrate.py"), out, "--exceedance",
                       "0.01"], capture_output=True, text=True)
if tool.returncode != 0:
    print(tool.stdout, tool.stderr)
tres = json.load(open(os.path.join(out, "calibration_tool.json")))
rep.check("tool_bonds", tres["bonds"], cal["intact_bonds"], 0, "equal")
rep.check("tool_s0", tres["cases"][0]["critical_stretch"], s0, 1e-9, "rel")
rc, text, rest, rest_dir, _ = r.run(scene, "restarted", sets, restart=out)
if rc != 0:
    print(text[-3000:])
rep.check("restart_exit_code", rc, 0, 0, "equal")
rs = pc.read_window_metrics(os.path.join(rest_dir, "solid", "window_metrics.csv"))
rf = pc.read_window_metrics(os.path.join(rest_dir, "fluid", "window_metrics.csv"))
rep.check("restart_last_t", float(rs["t"][-1]), float(so["t"][-1]), 0, "equal")
rep.check("restart_reports_window_7", 1.0 if "(window 7)" in text else 0.0, 1.0, 0, "equal")
for key in ("porosity", "broken_bonds", "mean_damage", "critical_stretch", "medium_force_x"):
    rep.check(f"restart_bitwise_{key}", float(rs[key][-1]), float(so[key][-1]), 0, "equal")
rep.check("restart_bitwise_permeability", float(rf["permeability"][-1]), float(fl["permeability"][-1]), 0, "equal")
# The restarted run's window_metrics.csv holds the earlier run's rows up to the restart, then its
# own: the whole file equals the uninterrupted run's, byte for byte.
for part in ("fluid", "solid"):
    with open(os.path.join(out, part, "window_metrics.csv")) as f1, \
            open(os.path.join(rest_dir, part, "window_metrics.csv")) as f2:
        rep.check(f"restart_{part}_window_metrics_identical", int(f1.read() == f2.read()), 1, 0, "equal")
rep.check("restart_calibrated_s0", (rest or {}).get("values", {}).get("solid.calibrated_s0", -1), s0, 0, "equal")
# The ensemble runner on the real programs: two seeds, one after another; mean and std of the
# porosity against the two runs' own files.
ens = os.path.join(a.work, "ensemble")
cmd = ["/usr/bin/python3", os.path.join(a.root, "tools", "porous_ensemble.py"), scene, "--out", ens, "--bin", a.bin,
       "--seeds", "1", "2", "--porosity", "0.5", "--g0", "10", "--jobs", "1"]
for s_ in sets[:-2]:  # seed and porosity come from the ensemble
    cmd += ["--set", s_]
e = subprocess.run(cmd, capture_output=True, text=True)
if e.returncode != 0:
    print(e.stdout[-2000:], e.stderr[-2000:])
rep.check("ensemble_exit_code", e.returncode, 0, 0, "equal")
runs = [pc.read_window_metrics(os.path.join(ens, f"p0.5_g10_s{k}", "solid", "window_metrics.csv"))["porosity"]
        for k in (1, 2)]
agg = pc.read_csv_columns(os.path.join(ens, "ensemble_p0.5_g10.csv"))
rep.check("ensemble_mean_porosity", float(agg["porosity_mean"][0]), 0.5 * (runs[0][0] + runs[1][0]), 1e-15, "abs")
rep.check("ensemble_std_porosity", float(agg["porosity_std"][0]), abs(runs[0][0] - runs[1][0]) / 2**0.5, 1e-15, "abs")
rep.check("ensemble_seeds_differ", int(runs[0][0] != runs[1][0]), 1, 0, "equal")
rep.finish()
