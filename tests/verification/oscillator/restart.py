#!/usr/bin/env python3
"""A run stopped half-way and restarted from its checkpoint ends bitwise identical to an
uninterrupted run. An interrupted (partial) checkpoint in the directory is ignored."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("oscillator_restart", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/oscillator.toml")
common = ["checkpoint.every=10", "coupling.window=0.05"]
rc, text, full, _, _ = r.run(scene, "full", common + ["run.end_time=4.0"])
rep.check("full_exit_code", rc, 0, 0, "equal")
rc, text, half, half_dir, _ = r.run(scene, "half", common + ["run.end_time=2.0", "checkpoint.on_stop=true"])
rep.check("half_exit_code", rc, 0, 0, "equal")
# a checkpoint that was interrupted while being written must be ignored
os.makedirs(os.path.join(half_dir, "checkpoints", "window_999999999.partial"), exist_ok=True)
rc, text, rest, _, _ = r.run(scene, "restarted", common + ["run.end_time=4.0"], restart=half_dir)
if rc != 0:
    print(text[-3000:])
rep.check("restart_exit_code", rc, 0, 0, "equal")
rep.check("restart_reports_window_40", 1.0 if "(window 40)" in text else 0.0, 1.0, 0, "equal")
fv, rv = (full or {}).get("values", {}), (rest or {}).get("values", {})
for key in ("mass1.x_final", "mass2.x_final", "mass1.v_final", "mass2.v_final", "mass1.error_max",
            "mass2.error_max"):
    rep.check(f"bitwise_{key}", rv.get(key, float("nan")), fv.get(key, float("inf")), 0, "equal")
rep.finish()
