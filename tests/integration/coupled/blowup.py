#!/usr/bin/env python3
"""A numerical blow-up inside either program of a coupled run stops the whole run quickly with
the program's own message and a non-zero status (the participant answers Error KIND_BLOW_UP,
the coupler stops with BlowUpError, status 3):
 - fluid: explicit diffusion at 9x its viscous limit (allowed on purpose), the coupler's own
   growth detector switched off so that the fluid's guard (NaN/Inf or divergence) fires;
 - solid: time step 3x the stable limit (allowed on purpose): the solid's guard fires."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_blowup", os.path.join(a.work, "metrics.json"))
cases = {
    "fluid": ("configs/verification/coupled_poiseuille_block.toml",
              ["fluid.dt=0.05", "fluid.allow_unstable_dt=true", "fluid.diffusion=\"explicit\"", "run.end_time=5",
               "coupling.blowup_growth=0", "coupling.blowup_limit=1e300"], "fluid blew up"),
    "solid": ("configs/verification/coupled_startup_free_block.toml",
              ["solid.dt_safety=3", "solid.allow_unstable_dt=true", "run.end_time=5"], "solid blew up"),
}
for name, (scene, sets, message) in cases.items():
    rc, text, m, out, secs = r.run(r.scene(scene), name, sets, timeout=120)
    rep.check(f"{name}_exit_code", rc, 3, 0, "equal")
    rep.check(f"{name}_message", 1 if message in text and "blow-up" in text else 0, 1, 0, "equal")
    rep.check(f"{name}_stops_within_s", secs, 30.0, 0, "at_most")
    if rc != 3:
        print(text[-3000:])
rep.finish()
