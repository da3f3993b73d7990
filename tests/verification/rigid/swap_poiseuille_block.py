#!/usr/bin/env python3
"""Swap the solid code: configs/verification/coupled_poiseuille_block.toml with the solid
participant's `program = "fsi-solid"` line changed to `program = "fsi-rigid"` (the only change;
the fsi-solid-specific check on the particle marker count is dropped from the copy).

fsi-rigid then sends the cube's surface markers on the nominal surface (6×6 per face at the
solid's spacing 0.05 m: 216 markers) and integrates the tractions the fluid samples there.
Reference: in steady plane Poiseuille flow the total force on a closed surface is 0 (pressure
force +G V and shear −G V cancel), within the scene's 5e-3 G V (the decay of the initial
parabola's offset); the force the fluid reports equals the rigid body's to round-off; the
torque about the cube centre is the analytic −μ ∮ ... = 0 by symmetry of u' about y = h/2 only for
a centred cube, so it is reported, not checked. Serial-implicit with two iterations per window
exercises fsi-rigid's save/restore (a wrong restore trips the window-start check)."""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("rigid_swap_poiseuille_block", os.path.join(a.work, "metrics.json"))
text = open(r.scene("configs/verification/coupled_poiseuille_block.toml")).read()
swapped = text.replace('program = "fsi-solid"', 'program = "fsi-rigid"', 1)
rep.check("one_line_changed", sum(p != q for p, q in zip(text.splitlines(), swapped.splitlines())), 1, 0, "equal")
swapped = re.sub(r'\[\[verification\]\]\nmetric = "solid.markers_loaded"\n(?:.*\n){3}', "", swapped)
scene = os.path.join(a.work, "rigid_poiseuille_block.toml")
with open(scene, "w") as f:
    f.write(swapped)

G, volume = 1.2, 0.3 ** 3
scale = G * volume
for name, sets in (("explicit", []),
                   ("implicit", ['coupling.scheme="serial-implicit"', "coupling.convergence.min_iterations=2"])):
    rc, out_text, m, out, secs = r.run(scene, name, sets)
    if rc != 0:
        print(out_text[-4000:])
    rep.check(f"{name}_exit_code", rc, 0, 0, "equal")
    v = (m or {}).get("values", {})
    rep.value(f"{name}_wall_s", secs)
    rep.check(f"{name}_markers", v.get("solid.markers", -1), 216, 0, "equal")
    for axis in "xyz":
        f_rigid = v.get(f"solid.force_{axis}", float("nan"))
        rep.check(f"{name}_force_{axis}_vs_analytic", f_rigid, 0.0, 5e-3 * scale, "abs")
        rep.check(f"{name}_force_{axis}_fluid_equals_rigid", v.get(f"fluid.force_{axis}", float("nan")), f_rigid,
                  1e-12 * scale, "abs")
        rep.value(f"{name}_torque_{axis}", v.get(f"solid.torque_{axis}", float("nan")))
    if name == "implicit":
        rep.check("implicit_iterations_per_window",
                  v.get("coupler.iterations_total", float("nan")) / max(v.get("coupler.windows", 1.0), 1.0), 2.0, 0,
                  "equal")
    rep.check(f"{name}_history_written", os.path.exists(os.path.join(out, "solid", "history.csv")), True, 0, "equal")
rep.finish()
