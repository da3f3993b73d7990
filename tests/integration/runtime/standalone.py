#!/usr/bin/env python3
"""Single-solver scenes run through the launcher as a user would (./fsi run): fsi-fluid and
fsi-solid alone, no coupler and no control channel; both write history.csv and their fields."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_standalone", os.path.join(a.work, "metrics.json"))
for name, scene, sets, files in (
        ("fluid", "configs/verification/fluid_tgv.toml", ["fluid.steps=10"],
         ["history.csv", "fluid.xmf"]),
        ("solid", "configs/verification/solid_run.toml", [], ["history.csv", "particles.xmf", "checkpoint.bin"])):
    rc, text, m, out, secs = r.run(r.scene(scene), name, sets)
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{name}_exit_code", rc, 0, 0, "equal")
    rep.check(f"{name}_alone_no_coupler", 0.0 if "fsi-coupler" in text else 1.0, 1.0, 0, "equal")
    for f in files:
        rep.check(f"{name}_wrote_{f}", 1.0 if os.path.exists(os.path.join(out, f)) else 0.0, 1.0, 0, "equal")
rep.finish()
