#!/usr/bin/env python3
"""The quasi-static solid in the coupled loop (issue 8): fsi-fluid + fsi-solid + fsi-coupler on
configs/verification/solid_qs_coupled.toml (the channel and cube of coupled_poiseuille_block.toml,
the cube clamped over its two lowest particle layers and quasi-static, loaded by the sampled
fluid tractions). For serial-explicit and serial-implicit (each window iterates at least twice,
each iteration restoring the solid's saved state: positions, velocities, bonds, motions, the
solved load): a run stopped
half-way and restarted from its checkpoint ends bit for bit like the uninterrupted run (marker
positions and tractions, OUT/solid/interface_r*.csv, and the solid's numeric metrics), and the
solid moved between the half-way stop and the end (the quasi-static solves ran).
--schemes=serial-implicit runs one scheme only.
fsi-fluid runs on 1 rank here: with 2 ranks the runs failed now and then while writing a
checkpoint (fsi-coupler: "cannot get file size ... window_N.partial/fluid_interface_r1.bin.tmp",
or fsi-fluid: "cannot rename ... fluid_interface_r1.bin.tmp"): fluid/src/coupled_run.cpp
write_checkpoint lets rank 0 answer while rank 1 may still be writing its interface file, which
the quasi-static solid's very short windows expose (a race outside the solid, reported)."""
import math
import os
import sys

here = os.path.dirname(__file__)
sys.path.insert(0, os.path.join(here, "..", "..", "lib"))
sys.path.insert(0, os.path.join(here, "..", "..", "integration", "coupled"))
from fsi_testlib import Report, Runner, args  # noqa: E402
import interface_csv  # noqa: E402

extra = [x for x in sys.argv if x.startswith("--schemes=")]
sys.argv = [x for x in sys.argv if not x.startswith("--schemes=")]
schemes = extra[0].split("=", 1)[1].split(",") if extra else ["serial-explicit", "serial-implicit"]
a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_quasi_static", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/solid_qs_coupled.toml")
qs = []


def max_position_difference(x, y):
    if [p["id"] for p in x] != [q["id"] for q in y] or not x:
        return float("nan")
    return max(math.dist((p["x"], p["y"], p["z"]), (q["x"], q["y"], q["z"])) for p, q in zip(x, y))


for scheme in schemes:
    common = qs + [f"coupling.scheme=\"{scheme}\"", "coupling.convergence.min_iterations=2", "checkpoint.every=5"]
    tag = scheme.split("-")[1]
    rc, text, full, full_dir, _ = r.run(scene, f"{tag}_full", common + ["run.end_time=0.5"])
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{tag}_full_exit_code", rc, 0, 0, "equal")
    rc, text, half, half_dir, _ = r.run(scene, f"{tag}_half", common + ["run.end_time=0.25", "checkpoint.on_stop=true"])
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{tag}_half_exit_code", rc, 0, 0, "equal")
    rc, text, rest, rest_dir, _ = r.run(scene, f"{tag}_restarted", common + ["run.end_time=0.5"], restart=half_dir)
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{tag}_restart_exit_code", rc, 0, 0, "equal")
    a_rows, b_rows = interface_csv.read(full_dir), interface_csv.read(rest_dir)
    h_rows = interface_csv.read(half_dir)
    rep.check(f"{tag}_markers", len(b_rows), len(a_rows), 0, "equal")
    rep.check(f"{tag}_bitwise_tractions", interface_csv.max_traction_difference(a_rows, b_rows), 0.0, 0, "equal")
    rep.check(f"{tag}_bitwise_marker_positions", max_position_difference(a_rows, b_rows), 0.0, 0, "equal")
    moved = max_position_difference(a_rows, h_rows)  # the solid deformed further between t = 0.25 and 0.5
    rep.value(f"{tag}_marker_motion_second_half_m", moved)
    rep.check(f"{tag}_solid_moved", moved, 1e-12, 0, "at_least")
    fv, rv = (full or {}).get("values", {}), (rest or {}).get("values", {})
    for key in sorted(k for k in fv if k.startswith("solid.") and not k.endswith("_total")):  # (per-process counters)
        if isinstance(fv[key], (int, float)):
            rep.check(f"{tag}_bitwise_{key}", rv.get(key, float("nan")), fv[key], 0, "equal")
rep.finish()
