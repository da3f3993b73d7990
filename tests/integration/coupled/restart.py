#!/usr/bin/env python3
"""A coupled fluid + solid run stopped half-way and restarted from its checkpoint (the coupler
sends Restore; fsi-fluid reads DIR/fluid.h5, fsi-solid DIR/solid.bin) ends with the same
tractions, bit for bit, as an uninterrupted run (same rank counts), for serial-explicit and
serial-implicit (whose windows restore the in-memory state too)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402
import interface_csv  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_restart", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/coupled_poiseuille_block.toml")
for scheme in ("serial-explicit", "serial-implicit"):
    common = [f"coupling.scheme=\"{scheme}\"", "coupling.convergence.min_iterations=2", "checkpoint.every=5"]
    tag = scheme.split("-")[1]
    rc, text, full, full_dir, _ = r.run(scene, f"{tag}_full", common + ["run.end_time=0.5"])
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{tag}_full_exit_code", rc, 0, 0, "equal")
    rc, text, half, half_dir, _ = r.run(scene, f"{tag}_half", common + ["run.end_time=0.25", "checkpoint.on_stop=true"])
    rep.check(f"{tag}_half_exit_code", rc, 0, 0, "equal")
    rc, text, rest, rest_dir, _ = r.run(scene, f"{tag}_restarted", common + ["run.end_time=0.5"], restart=half_dir)
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{tag}_restart_exit_code", rc, 0, 0, "equal")
    rep.check(f"{tag}_restart_reports_window_5", 1.0 if "(window 5)" in text else 0.0, 1.0, 0, "equal")
    a_rows, b_rows = interface_csv.read(full_dir), interface_csv.read(rest_dir)
    rep.check(f"{tag}_markers", len(b_rows), len(a_rows), 0, "equal")
    rep.check(f"{tag}_bitwise_tractions", interface_csv.max_traction_difference(a_rows, b_rows), 0.0, 0, "equal")
    fv, rv = (full or {}).get("values", {}), (rest or {}).get("values", {})
    for key in ("solid.force_x", "fluid.force_x", "fluid.kinetic_energy", "fluid.t_final", "solid.t_final",
                "solid.impulse_x", "solid.momentum_x"):
        rep.check(f"{tag}_bitwise_{key}", rv.get(key, float("nan")), fv.get(key, float("inf")), 0, "equal")
rep.finish()
