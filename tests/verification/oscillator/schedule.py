#!/usr/bin/env python3
"""A schedule of phases switches scheme and sub-cycling on window edges: serial-explicit until
t = 1 s, then serial-implicit with IQN-ILS and mass 1 sub-cycled 4x. history.csv must show the
phase per window, one iteration per explicit window, several per implicit one, and the
substeps of each phase."""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("oscillator_schedule", os.path.join(a.work, "metrics.json"))
text = open(r.scene("configs/verification/oscillator.toml")).read()
text = text.replace('scheme = "serial-implicit"', 'scheme = "serial-explicit"', 1)
text += '''
[[schedule]]
start = 1.0
name = "implicit"
scheme = "serial-implicit"
substeps_second = 4
settings = ["mass1.trajectory=false"]
'''
scene = os.path.join(a.work, "schedule.toml")
with open(scene, "w") as f:
    f.write(text)
rc, out, m, out_dir, _ = r.run(scene, "run", ["run.end_time=2.0", "verification.0.reference=1e9",
                                              "verification.1.reference=1e9"])
if rc != 0:
    print(out[-3000:])
rep.check("exit_code", rc, 0, 0, "equal")
rows = list(csv.DictReader(open(os.path.join(out_dir, "history.csv"))))
early = [x for x in rows if float(x["t1"]) <= 1.0 + 1e-12]
late = [x for x in rows if float(x["t0"]) >= 1.0 - 1e-12]
rep.check("windows_before_switch", len(early), 20, 0, "equal")
rep.check("windows_after_switch", len(late), 20, 0, "equal")
rep.check("phase_before", max(float(x["phase"]) for x in early), 0, 0, "equal")
rep.check("phase_after", min(float(x["phase"]) for x in late), 1, 0, "equal")
rep.check("explicit_one_iteration", max(float(x["iterations"]) for x in early), 1, 0, "equal")
rep.check("implicit_iterates", max(float(x["iterations"]) for x in late), 2, 0, "at_least")
sub = "substeps_second"
rep.check("substeps_before", max(float(x[sub]) for x in early), 1, 0, "equal")
rep.check("substeps_after", min(float(x[sub]) for x in late), 4, 0, "equal")
traj = list(csv.DictReader(open(os.path.join(out_dir, "mass1.csv"))))
rep.check("phase_setting_stops_mass1_trajectory", max(float(x["t"]) for x in traj), 1.0, 1e-12, "abs")
rep.check("mass2_trajectory_goes_on", max(float(x["t"]) for x in csv.DictReader(open(os.path.join(out_dir, "mass2.csv")))),
          2.0, 1e-12, "abs")
bad = os.path.join(a.work, "bad_setting.toml")
with open(bad, "w") as f:
    f.write(text.replace("mass1.trajectory=false", "mass1.colour=blue"))
rc, bad_out, *_ = r.run(bad, "bad_setting", ["run.end_time=2.0"])
rep.check("unknown_setting_fails", rc, 1, 0, "at_least")
rep.check("unknown_setting_named", 1.0 if "unknown phase setting 'colour=blue'" in bad_out else 0.0, 1.0, 0, "equal")
rep.check("phase_logged", 1.0 if "phase 'implicit'" in out else 0.0, 1.0, 0, "equal")
rep.finish()
