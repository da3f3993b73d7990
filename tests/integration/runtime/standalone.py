#!/usr/bin/env python3
"""Single-solver scenes run through the launcher as a user would (./fsi run): fsi-fluid and
fsi-solid alone, no coupler and no control channel; both write history.csv and their fields, print
a progress line (time, step, rate, ETA) as coupled runs do, and end with a time breakdown (the
fluid's names momentum, Helmholtz, Poisson, halos and output)."""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_standalone", os.path.join(a.work, "metrics.json"))
PROGRESS = {"fluid": r"^\[fluid\] t = \S+ s  step \d+ / 10  \S+ steps/s  ETA \d+ s$",
            "solid": r"^\[solid\] t = \S+ / \S+ s  step \d+  \S+ steps/s  ETA \d+ s$"}
BREAKDOWN = {"fluid": ["momentum", "helmholtz", "poisson", "halos", "output"],
             "solid": ["integrate", "bonds", "contact"]}
for name, scene, sets, files in (
        ("fluid", "configs/verification/fluid_tgv.toml", ["fluid.steps=10", "output.progress_interval=0"],
         ["history.csv", "fluid.xmf"]),
        ("solid", "configs/verification/solid_run.toml", ["output.progress_interval=0"],
         ["history.csv", "particles.xmf", "checkpoint.bin"])):
    rc, text, m, out, secs = r.run(r.scene(scene), name, sets)
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{name}_exit_code", rc, 0, 0, "equal")
    rep.check(f"{name}_alone_no_coupler", 0.0 if "fsi-coupler" in text else 1.0, 1.0, 0, "equal")
    for f in files:
        rep.check(f"{name}_wrote_{f}", 1.0 if os.path.exists(os.path.join(out, f)) else 0.0, 1.0, 0, "equal")
    progress = [ln for ln in text.splitlines() if re.match(PROGRESS[name], ln)]
    rep.check(f"{name}_progress_lines", len(progress), 2, 0, "at_least")
    breakdown = next((ln for ln in text.splitlines() if ln.startswith(f"fsi-{name}: time breakdown")), "")
    for part in BREAKDOWN[name]:
        rep.check(f"{name}_time_breakdown_{part}", 1.0 if re.search(rf"\b{part}\b", breakdown) else 0.0, 1.0, 0,
                  "equal")
rep.finish()
