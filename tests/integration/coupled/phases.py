#!/usr/bin/env python3
"""Schedule phases switch participant settings (docs/protocol.md, Advance.settings): fsi-solid
accepts "breaking" (true|false) from the phase's first window on, and both programs reject a key
they do not know with a clear error (the run stops non-zero). The free cube of
coupled_startup_free_block.toml with a tiny critical stretch (1e-9: the start-up flow's loads
stretch bonds by ~1e-7) breaks bonds only when a phase turns breaking on."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_phases", os.path.join(a.work, "metrics.json"))
with open(r.scene("configs/verification/coupled_startup_free_block.toml")) as f:
    base = f.read().replace("breaking = false", "breaking = true\ncritical_stretch = 1e-9")
# Broken apart, the cube has no markers left (isolated particles carry no net vector area): the
# scene's markers_loaded check becomes "the solid reached the end time".
base = base.replace('metric = "solid.markers_loaded"\nreference = 152', 'metric = "solid.t_final"\nreference = 0.4')


def phase(start, settings):
    items = ", ".join(f'"{s}"' for s in settings)
    return f'\n[[schedule]]\nstart = {start}\nsettings = [{items}]\n'


cases = {
    "never": phase(0.0, ["solid.breaking=false"]),
    "later": phase(0.0, ["solid.breaking=false"]) + phase(0.25, ["solid.breaking=true"]),
    "bad_solid_key": phase(0.0, ["solid.bogus=1"]),
    "bad_fluid_key": phase(0.0, ["fluid.bogus=1"]),
}
res = {}
for name, extra in cases.items():
    path = os.path.join(a.work, f"{name}.toml")
    with open(path, "w") as f:
        f.write(base + extra)
    rc, text, m, out, secs = r.run(path, name, ["run.end_time=0.4"])
    res[name] = (rc, text, (m or {}).get("values", {}))
for name in ("never", "later"):
    rc, text, v = res[name]
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{name}_exit_code", rc, 0, 0, "equal")
rep.check("never_broken_bonds", res["never"][2].get("solid.broken_bonds", -1), 0, 0, "equal")
rep.check("later_broken_bonds", res["later"][2].get("solid.broken_bonds", -1), 1, 0, "at_least")
rep.value("later_broken_bonds", res["later"][2].get("solid.broken_bonds", -1))
for name, msg in (("bad_solid_key", "fsi-solid knows the phase setting"), ("bad_fluid_key", "fsi-fluid knows the phase setting")):
    rc, text, _ = res[name]
    rep.check(f"{name}_fails", 1 if rc != 0 else 0, 1, 0, "equal")
    rep.check(f"{name}_message", 1 if msg in text else 0, 1, 0, "equal")
rep.finish()
