#!/usr/bin/env python3
"""Every scene shipped under configs/ runs through ./fsi run as the README says (shortened with
--set where its full run is long) and exits 0 without an error line; a verification scene writes
metrics.json whose checks pass; a coupled one reports exactly the participant metrics
tools/fsi_metrics.py declares (what [[verification]] metrics are validated against). A scene added to configs/ without an
entry here fails the test, so no shipped scene can break unnoticed.

Validate-only mode (VALIDATE_ONLY): the seed's full-resolution scenes (configs/seed/, 12 files from
tools/make_seed_scenes.py, each a 128×64×64 run of hours) cost too much to run 12 times even
shortened; one (SEED_RUN) runs shortened like the others, the other 11 go through ./fsi run's
whole validation chain (fsi-coupler and every participant's --check and the launcher's checks:
tools/fsi_run.py resolve) without running, with the solid lattice coarsened (SEED_COARSE_SOLID:
at full resolution each solid --check builds ~80k particles and their stable step, 17 s per
scene on the shared machine, 3 min for 11); the fluid, coupling and schedule as shipped. The files
differ only in porosity and exceedance, and the generator must reproduce every one
(tools/make_seed_scenes.py --check)."""
import argparse
import contextlib
import glob
import io
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, Runner, args, check_reported_metrics  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools"))
import fsi_run  # noqa: E402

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
                                     "fluid.grid=[32,16,16]", "solid.spacing=6.25e-3", "fluid.diffusion=implicit", "fluid.dt=0.01",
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
    V + "solid_qs_contact.toml": ([], [], True),
    V + "solid_qs_crack_path.toml": (['verify.orders=["all"]'], [], True),
    V + "solid_qs_coupled.toml": (["run.end_time=0.1"], [], False),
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
    # the channel momentum balance in full (about 4 s); its slip check
    V + "coupled_channel_momentum.toml": ([], [], True),
    # the elastic cantilever shortened to 20 windows (tests/verification/fsi/cantilever.py: in full)
    V + "coupled_cantilever.toml": (["run.end_time=0.1"], [], True),
    # sphere drag at Re 20 / 100 (tests/verification/fsi/sphere_drag.py: in full, label slow) in a
    # 6D × 4D × 4D box at D/Δ = 8 to t = 2 D/U (about 4 s each); their slip check
} | {V + f"fsi_sphere_drag_re{re}.toml": (["fluid.grid=[48,32,32]", "fluid.length=[6.0,4.0,4.0]",
                                          "solid.shape[0].center=[2.5,2.0,2.0]", "solid.spacing=0.125",
                                          "run.end_time=2.0"], [], True) for re in (20, 100)}
# every scene the README and docs/ name exists (a renamed scene leaves no dead command behind)
named, missing = 0, 0
for doc in ["README.md"] + sorted(glob.glob(os.path.join(a.root, "docs", "*.md"))):
    text = open(os.path.join(a.root, doc)).read()
    for no, ln in enumerate(text.splitlines(), start=1):
        for rel in re.findall(r"configs/[A-Za-z0-9_./-]*?\.toml", ln):
            named += 1
            if not os.path.isfile(os.path.join(a.root, rel)):
                missing += 1
                print(f"{os.path.relpath(doc, a.root)}:{no}: names {rel}, which does not exist")
rep.value("doc_scene_paths", named)
rep.check("doc_scenes_missing", missing, 0, 0, "equal")
# the seed scenes (see the docstring): one shortened to three windows, one per phase, on a 32×16×16
# grid with D = 2Δ_s = 0.0125 m and a ghost layer three of its particles thick; E = 1e9 kept
SEED = "configs/seed/"
SEED_RUN = SEED + "seed_phi065_exc001.toml"
SEED_COARSE_SOLID = ["solid.spacing=6.25e-3", "solid.shape[0].diameter=0.0125", "solid.shape[1].min=[0.025,-0.01875,0.0]"]
SCENES[SEED_RUN] = (["run.end_time=0.03", "schedule[1].start=0.01", "schedule[2].start=0.02", "fluid.grid=[32,16,16]",
                     "fluid.channel.grain_diameter=0.0125", "coupling.window=0.01",
                     "output.fields_every=0", "checkpoint.every=0"] + SEED_COARSE_SOLID, [], False)
VALIDATE_ONLY = sorted(os.path.relpath(p, a.root) for p in glob.glob(os.path.join(a.root, SEED, "*.toml"))
                       if os.path.relpath(p, a.root) != SEED_RUN)


def validate(rel):
    """(ok, text) of ./fsi run's validation chain on the scene (its solid coarsened), without running it."""
    ns = argparse.Namespace(scene=os.path.join(a.root, rel), set=list(SEED_COARSE_SOLID), restart=None)
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()), \
                tempfile.TemporaryDirectory() as tmp:
            fsi_run.resolve(ns, os.path.abspath(a.bin), tmp)
    except SystemExit as e:
        return False, f"exit {e.code}: {err.getvalue()}"
    return True, err.getvalue()


gen = subprocess.run([sys.executable, os.path.join(a.root, "tools", "make_seed_scenes.py"), "--check"],
                     capture_output=True, text=True)
print(f"--- tools/make_seed_scenes.py --check: exit {gen.returncode} {gen.stderr.strip()}")
rep.check("seed_scenes_generated", 1.0 if gen.returncode == 0 else 0.0, 1.0, 0, "equal")
shipped = sorted(os.path.relpath(p, a.root) for p in glob.glob(os.path.join(a.root, "configs", "**", "*.toml"),
                                                                recursive=True))
for rel in shipped:
    key = re.sub("[^a-z0-9]+", "_", os.path.splitext(os.path.basename(rel))[0].lower())
    rep.check(f"{key}_listed", 1.0 if rel in SCENES or rel in VALIDATE_ONLY else 0.0, 1.0, 0, "equal")
    if rel in VALIDATE_ONLY:
        ok, text = validate(rel)
        print(f"--- {rel}: validated, {'ok' if ok else 'REJECTED: ' + text[-2500:]}")
        rep.check(f"{key}_validates", 1.0 if ok else 0.0, 1.0, 0, "equal")
        continue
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
    if ok and metrics and any(k.startswith("coupler.") for k in metrics.get("values", {})):
        # a coupled verification scene: every participant's metrics, as ./fsi run validates them
        check_reported_metrics(rep, key, out, metrics, os.path.join(a.root, "tools"))
rep.finish()
