#!/usr/bin/env python3
"""The same scene gives bitwise identical results in MPMD and separate-launch mode."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("oscillator_launch_modes", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/oscillator.toml")
res = {}
for mode in ("mpmd", "separate"):
    rc, text, m, out, secs = r.run(scene, mode, ["run.end_time=2.0"], launch=mode)
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{mode}_exit_code", rc, 0, 0, "equal")
    res[mode] = (m or {}).get("values", {})
    rep.value(f"{mode}_wall_s", secs)
for key in ("mass1.x_final", "mass2.x_final", "mass1.v_final", "mass2.v_final", "coupler.iterations_total"):
    rep.check(f"identical_{key}", res["separate"].get(key, float("nan")), res["mpmd"].get(key, float("inf")), 0,
              "equal")
rep.finish()
