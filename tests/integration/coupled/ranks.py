#!/usr/bin/env python3
"""The coupled exchange does not depend on the rank counts: the fluid on 1, 2 (default) and 4
(2 x 2 pencils) ranks and the solid on 1 and 2 ranks give the same tractions at every marker id
to round-off (the fluid's Poisson solves differ in summation order only), and the same number
of markers, each evaluated by exactly one fluid rank (fluid.force = solid.force). With adaptive
windows the coupler follows the fluid's suggested (stable) step; with sub-cycling both programs
take exactly the steps the coupler's max_dt asks for."""
import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402
import interface_csv  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_ranks", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/coupled_poiseuille_block.toml")
layouts = {"f1_s1": (1, 1), "f2_s1": (2, 1), "f4_s2": (4, 2)}
with open(scene) as f:
    text0 = f.read()
rows, values = {}, {}
for name, (nf, ns) in layouts.items():
    # --set cannot address one [[participant]] entry: write a copy with the rank counts changed
    counts = iter((nf, ns))
    text = re.sub(r"(?m)^ranks = \d+$", lambda _: f"ranks = {next(counts)}", text0)
    path = os.path.join(a.work, f"{name}.toml")
    with open(path, "w") as f:
        f.write(text)
    rc, text, m, out, secs = r.run(path, name, ["run.end_time=0.2"])
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{name}_exit_code", rc, 0, 0, "equal")
    rep.value(f"{name}_wall_s", secs)
    rows[name], values[name] = interface_csv.read(out), (m or {}).get("values", {})
    rep.check(f"{name}_markers_loaded", values[name].get("solid.markers_loaded", -1), 152, 0, "equal")
    rep.check(f"{name}_fluid_force_equals_solid", values[name].get("fluid.force_x", float("nan")),
              values[name].get("solid.force_x", float("inf")), 1e-15, "abs")
for name in ("f2_s1", "f4_s2"):
    rep.check(f"{name}_vs_f1_s1_traction", interface_csv.max_traction_difference(rows["f1_s1"], rows[name]), 1e-12,
              0, "at_most")

# Adaptive windows: after the first window, each window is the fluid's suggested step, its CFL
# limit 0.9·√3Δ/max(|u|+|v|+|w|) with max|u| ≈ U_max = G h²/(8μ) = 1.5 m/s (within 1 %).
rc, text, m, out, secs = r.run(scene, "adaptive", ["coupling.adaptive_window=true", "coupling.window=0.2"])
rep.check("adaptive_exit_code", rc, 0, 0, "equal")
with open(os.path.join(out, "history.csv")) as f:
    hist = list(csv.DictReader(f))
expected = 0.9 * 3 ** 0.5 * (1.0 / 16) / 1.5
rep.check("adaptive_windows", len(hist), 1 + math.ceil((0.5 - 0.2) / expected), 1, "abs")
rep.check("adaptive_suggested_dt", float(hist[0]["suggested_dt_first"]), expected, 0.01, "rel")
rep.check("adaptive_window_follows", max(abs(float(b["dt"]) - float(a_["suggested_dt_first"]))
                                         for a_, b in zip(hist[1:-2], hist[2:-1])), 1e-15, 0, "at_most")

# Sub-cycling: substeps_first/second = k make the coupler send max_dt = window/k; both programs
# then take exactly k equal steps per window (their own stable steps are larger).
rc, text, m, out, secs = r.run(scene, "substeps", ["coupling.substeps_first=3", "coupling.substeps_second=100",
                                                   "run.end_time=0.2"])
rep.check("substeps_exit_code", rc, 0, 0, "equal")
sv = (m or {}).get("values", {})
rep.check("substeps_fluid", sv.get("coupler.substeps_fluid", -1), 4 * 3, 0, "equal")
rep.check("substeps_solid", sv.get("coupler.substeps_solid", -1), 4 * 100, 0, "equal")
rep.check("substeps_fluid_steps_total", sv.get("fluid.steps_total", -1), 4 * 3, 0, "equal")
rep.finish()
