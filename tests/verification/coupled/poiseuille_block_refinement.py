#!/usr/bin/env python3
"""Grid refinement of the coupled Poiseuille-block case (label "slow"): the largest traction error
at the solid's markers and the net force on the cube fall as Δ² over 16, 32 and 64 cells across
the channel (observed order ≥ 1.9 between each pair); see poiseuille_block.py for the reference."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "integration", "coupled"))
from fsi_testlib import Report, Runner, args  # noqa: E402
import interface_csv  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_poiseuille_block_refinement", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/coupled_poiseuille_block.toml")
G, mu, h, ub = 1.2, 0.1, 1.0, 1.0  # as in the scene


def error(rows):
    err = tmax = 0.0
    for q in rows:
        du = G / (2 * mu) * (h - 2 * q["y"])
        ref = (G * q["x"] * q["nx"] + mu * du * q["ny"], G * q["x"] * q["ny"] + mu * du * q["nx"], G * q["x"] * q["nz"])
        err = max(err, math.dist((q["tx"], q["ty"], q["tz"]), ref))
        tmax = max(tmax, math.hypot(*ref))
    return err / tmax


res = {}
for n in (16, 32, 64):
    bulk = ub * (1 + 1 / (2 * n * n))  # exact initial parabola on n cells
    rc, text, m, out, secs = r.run(scene, f"n{n}", [f"fluid.grid=[{n}, {n}, {n // 2}]", f"fluid.bulk_velocity={bulk!r}"],
                                   timeout=900)
    if rc != 0:
        print(text[-3000:])
    rep.check(f"n{n}_exit_code", rc, 0, 0, "equal")
    v = (m or {}).get("values", {})
    res[n] = (error(interface_csv.read(out)), abs(v.get("solid.force_x", float("nan"))))
    rep.value(f"n{n}_traction_error_max_rel", res[n][0])
    rep.value(f"n{n}_force_x", res[n][1])
    rep.value(f"n{n}_wall_s", secs)
for c, f in ((16, 32), (32, 64)):
    rep.check(f"traction_order_{c}_{f}", math.log2(res[c][0] / res[f][0]), 1.9, 0, "at_least")
    rep.check(f"force_order_{c}_{f}", math.log2(res[c][1] / res[f][1]), 1.9, 0, "at_least")
rep.finish()
