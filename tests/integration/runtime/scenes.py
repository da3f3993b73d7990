#!/usr/bin/env python3
"""Every scene shipped under configs/ runs through ./fsi run as the README says (shortened with
--set where its full run is long) and exits 0 without an error line; a verification scene writes
metrics.json whose checks pass. A scene added to configs/ without an
entry here fails the test, so no shipped scene can break unnoticed."""
import glob
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_scenes", os.path.join(a.work, "metrics.json"))
V = "configs/verification/"
# scene: (--set overrides that shorten it, extra launcher flags, whether it writes metrics.json);
# every shortened verification scene still passes its checks
SCENES = {
    # the demo, shortened into its fracture phase on a coarser grid (its own chain test:
    # tests/integration/porous_tools/porous_channel.py)
    "configs/porous_channel.toml": (["run.end_time=0.03", "schedule[1].start=0.01", "schedule[2].start=0.02",
                                     "fluid.grid=[32,16,16]", "solid.spacing=6.25e-3", "fluid.dt=0.01",
                                     "coupling.window=0.01", "output.fields_every=0", "checkpoint.every=0"], [], False),
    V + "oscillator_implicit.toml": (["run.end_time=0.2"], [], True),
    "configs/cavity.toml": (["fluid.steps=5"], [], False),
    V + "oscillator.toml": (["run.end_time=1.0"], [], True),
    V + "oscillator_stiff.toml": (["run.end_time=0.5"], [], True),
    V + "coupled_poiseuille_block.toml": (["run.end_time=0.1"], [], True),
    V + "coupled_startup_free_block.toml": (["run.end_time=0.1"], [], True),
    # the scene itself shortened; its fluid_verify cases run in full (a few seconds each)
    V + "fluid_tgv.toml": (["run.end_time=0.05"], [], True),
    V + "fluid_poiseuille.toml": (["fluid.steps=5"], [], True),
    V + "fluid_channel_inout.toml": (["fluid.steps=5"], [], True),
    V + "fluid_bc_combos.toml": (["fluid.steps=5"], [], True),
    V + "solid_run.toml": ([], [], False),
    # the solid verification programs in full, as their ctests (3-10 s each)
    V + "solid_wave.toml": ([], [], True),
    V + "solid_energy.toml": ([], [], True),
    V + "solid_static.toml": ([], [], True),
    V + "solid_fracture_energy.toml": ([], [], True),
    V + "solid_notch.toml": ([], [], True),
    V + "solid_decomposition.toml": ([], [], True),
    V + "solid_qs_block.toml": ([], [], True),
    V + "solid_qs_cantilever.toml": ([], [], True),
    V + "solid_qs_beam.toml": ([], [], True),
    V + "solid_qs_fragments.toml": ([], [], True),
    V + "solid_qs_notch.toml": ([], [], True),
    # the fluid_ibm_verify harness's scene: alone it is the empty periodic box
    V + "fluid_ibm_sphere_array.toml": (["fluid.steps=5"], [], False),
    # two-way FSI: both in full (about 5 s each); their momentum and slip checks
    V + "coupled_sphere_array.toml": ([], [], True),
    V + "coupled_oscillating_sphere.toml": (["run.end_time=0.5"], [], True),
    # the elastic cantilever shortened to 20 windows (tests/verification/fsi/cantilever.py: in full)
    V + "coupled_cantilever.toml": (["run.end_time=0.1"], [], True),
}
shipped = sorted(os.path.relpath(p, a.root) for p in glob.glob(os.path.join(a.root, "configs", "**", "*.toml"),
                                                                recursive=True))
for rel in shipped:
    key = re.sub("[^a-z0-9]+", "_", os.path.splitext(os.path.basename(rel))[0].lower())
    rep.check(f"{key}_listed", 1.0 if rel in SCENES else 0.0, 1.0, 0, "equal")
    if rel not in SCENES:
        continue
    sets, extra, verifies = SCENES[rel]
    out = os.path.join(a.work, key)
    proc = subprocess.run(r.command(r.scene(rel), out, sets) + extra, env=ENV, capture_output=True, text=True,
                          timeout=300)
    text = proc.stdout + proc.stderr
    mpath = os.path.join(out, "metrics.json")
    metrics = json.load(open(mpath)) if os.path.exists(mpath) else None
    verdict_ok = metrics is not None and proc.returncode == (0 if metrics.get("passed") else 1)
    ok = proc.returncode == 0 and (not verifies or verdict_ok)
    if not ok:
        print(f"--- {rel}: exit {proc.returncode}\n{text[-2500:]}")
    else:
        print(f"--- {rel}: exit {proc.returncode}" + (f", verification passed={metrics.get('passed')}" if metrics else ""))
    rep.check(f"{key}_runs", 1.0 if ok else 0.0, 1.0, 0, "equal")
    rep.check(f"{key}_no_error", 0.0 if re.search(r"(^|\n)\S+: error: |Traceback", text) else 1.0, 1.0, 0, "equal")
    if verifies:
        rep.check(f"{key}_writes_metrics", 1.0 if metrics and metrics.get("checks") else 0.0, 1.0, 0, "equal")
rep.finish()
