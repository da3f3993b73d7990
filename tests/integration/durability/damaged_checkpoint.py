#!/usr/bin/env python3
"""Restarts from damaged checkpoints (issue 9, "Nothing lost").

A coupled fluid + solid run (configs/verification/coupled_poiseuille_block.toml, 2 fluid ranks)
writes checkpoints at windows 4 and 9 (every 5 windows, on stop); each checkpoint carries a
manifest with the size and SHA-256 of every file. For each kind of damage to the newest
checkpoint — truncation, appended garbage, a flipped byte, a NaN written into a field of the
fluid's or the solid's file — a restart must skip it with a message naming the checkpoint, the
file and what is wrong, continue from window 4 and end exactly (bit for bit) where an
uninterrupted run ends. Damage the manifest cannot see (a NaN written and the manifest rewritten
to match, as if a participant had written it) must be refused by the participant's reader
naming the file and the field. A restart with a changed fluid.grid or solid.spacing must name
the key and exit non-zero, no program crashing. (Open MPI's mpirun itself sometimes hangs or
crashes after aborting such a job: the launcher must still end, with the program's status; what
mpirun did is recorded as a value, launch.py.)"""
import glob
import hashlib
import os
import shutil
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402
from launch import launch, mpirun_trouble, program_crashed  # noqa: E402

import h5py  # noqa: E402  (Debian python3-h5py)

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("durability_damaged_checkpoint", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/coupled_poiseuille_block.toml")
common = ["checkpoint.every=5", "checkpoint.keep=3", "checkpoint.on_stop=true"]


def show(text):
    print("\n".join(text.splitlines()[-40:]))


def rewrite_manifest(ck):
    """Recomputes manifest.sha256 of checkpoint ck over its current files (hides the damage)."""
    lines = ["fsi-checkpoint-manifest v1"]
    for path in sorted(glob.glob(os.path.join(ck, "*"))):
        name = os.path.basename(path)
        if name == "manifest.sha256":
            continue
        data = open(path, "rb").read()
        lines.append(f"{hashlib.sha256(data).hexdigest()} {len(data)} {name}")
    with open(os.path.join(ck, "manifest.sha256"), "w") as f:
        f.write("\n".join(lines) + "\n")


def truncate(path):
    with open(path, "r+b") as f:
        f.truncate(os.path.getsize(path) // 2)


def append_garbage(path):
    with open(path, "ab") as f:
        f.write(b"\x00garbage\xff" * 10)


def flip_byte(path):
    with open(path, "r+b") as f:
        f.seek(os.path.getsize(path) // 2)
        b = f.read(1)
        f.seek(-1, 1)
        f.write(bytes([b[0] ^ 0x10]))


def nan_in_fluid(path):
    with h5py.File(path, "r+") as f:
        f["u"][3, 4, 5] = float("nan")


SOLID_HEADER = 8 + 4 * 8 + 4 * 8 + 3 * 8 + 8  # magic, 4 int64, 4 double, 3 int64, 1 double (solid/src/checkpoint.cpp, v3)


def nan_in_solid(path):
    with open(path, "r+b") as f:
        n = struct.unpack("<q", open(path, "rb").read(16)[8:16])[0]
        f.seek(SOLID_HEADER + 3 * n * 8 + 7 * 8)  # vx of particle 7
        f.write(struct.pack("<d", float("nan")))


rc, text, _, half_dir, secs = r.run(scene, "source", common + ["run.end_time=0.5"])
if rc != 0:
    show(text)
rep.check("source_run_exit_code", rc, 0, 0, "equal")
rep.value("source_run_s", secs)
cks = sorted(glob.glob(os.path.join(half_dir, "checkpoints", "window_*")))
rep.check("source_checkpoints", len(cks), 2, 0, "equal")  # window 4 and window 9 (on stop)
for ck in cks:
    rep.check(f"manifest_in_{os.path.basename(ck)}", float(os.path.exists(os.path.join(ck, "manifest.sha256"))),
              1.0, 0, "equal")
# window 9 is the end of the run: restarting from it has nothing left to do, so the restarts
# run to 0.75 s and the reference is an uninterrupted run to 0.75 s.
rc, text, ref, _, _ = r.run(scene, "reference", common + ["run.end_time=0.75"])
rep.check("reference_exit_code", rc, 0, 0, "equal")
ref_values = (ref or {}).get("values", {})
KEYS = ("fluid.kinetic_energy", "solid.force_x", "fluid.t_final", "solid.t_final")

damages = [("truncate", "fluid.h5", truncate, "(truncated)"),
           ("append", "solid.bin", append_garbage, "(data appended)"),
           ("flip", "fluid.h5", flip_byte, "SHA-256"),
           ("nan_fluid", "fluid.h5", nan_in_fluid, "SHA-256"),
           ("nan_solid", "solid.bin", nan_in_solid, "SHA-256")]
for tag, victim, damage, reason in damages:
    src = os.path.join(a.work, f"src_{tag}")
    shutil.rmtree(src, ignore_errors=True)
    shutil.copytree(half_dir, src, ignore=shutil.ignore_patterns("*.sock"))
    newest = sorted(glob.glob(os.path.join(src, "checkpoints", "window_*")))[-1]
    damage(os.path.join(newest, victim))
    rc, text, m, _, _ = r.run(scene, f"restart_{tag}", common + ["run.end_time=0.75"], restart=src)
    if rc != 0:
        show(text)
    rep.check(f"{tag}_restart_exit_code", rc, 0, 0, "equal")
    skip_line = next((ln for ln in text.splitlines() if "skipping checkpoint window_000000009" in ln), "")
    print(f"{tag}: {skip_line.strip()}")
    rep.check(f"{tag}_skip_names_file_and_reason", float(victim in skip_line and reason in skip_line), 1.0, 0, "equal")
    rep.check(f"{tag}_resumes_from_window_4", float("(window 5)" in text), 1.0, 0, "equal")
    vals = (m or {}).get("values", {})
    for key in KEYS:
        rep.check(f"{tag}_bitwise_{key}", vals.get(key, float("nan")), ref_values.get(key, float("inf")), 0, "equal")



def refused(tag, source, sets, expect, name):
    """A restart that must fail: non-zero exit, a line containing `expect` and `name`."""
    rc, text, _, hung = launch(r, scene, os.path.join(a.work, tag), common + ["run.end_time=0.75"] + sets,
                               restart=source)
    mpirun_trouble(rep, tag, text, hung)
    line = next((ln for ln in text.splitlines() if expect in ln and name in ln), "")
    print(f"{tag}: exit {rc}: {line.strip()}")
    if not line:
        show(text)
    rep.check(f"{tag}_exit_code_nonzero", float(rc != 0), 1.0, 0, "equal")
    rep.check(f"{tag}_names_{name}", float(bool(line)), 1.0, 0, "equal")
    rep.check(f"{tag}_no_program_crash", float(not program_crashed(text)), 1.0, 0, "equal")


# Damage the manifest cannot see: the participants' readers refuse it, naming file and field.
for tag, victim, damage, expect in [("hidden_nan_fluid", "fluid.h5", nan_in_fluid, "values of 'u' are not finite"),
                                    ("hidden_nan_solid", "solid.bin", nan_in_solid, "vx of particle 7 is nan")]:
    src = os.path.join(a.work, f"src_{tag}")
    shutil.rmtree(src, ignore_errors=True)
    shutil.copytree(half_dir, src, ignore=shutil.ignore_patterns("*.sock"))
    newest = sorted(glob.glob(os.path.join(src, "checkpoints", "window_*")))[-1]
    damage(os.path.join(newest, victim))
    rewrite_manifest(newest)
    refused(f"restart_{tag}", src, [], expect, victim)

# A standalone fluid run (no coupler, no manifest): its restart reads the newest fluid_*.h5
# that the fluid's reader accepts; appended bytes are caught by the HDF5 end-of-allocation check.
tgv = r.scene("configs/verification/fluid_tgv.toml")
tgv_sets = ["checkpoint.every=20", "checkpoint.keep=3", "checkpoint.on_stop=true"]
rc, _, _, tgv_src, _ = r.run(tgv, "tgv_source", tgv_sets + ["run.end_time=0.5"])
rep.check("tgv_source_exit_code", rc, 0, 0, "equal")
rc, _, _, tgv_ref, _ = r.run(tgv, "tgv_reference", tgv_sets + ["run.end_time=1.0"])
rep.check("tgv_reference_exit_code", rc, 0, 0, "equal")
tgv_newest = sorted(glob.glob(os.path.join(tgv_src, "checkpoints", "fluid_*.h5")))[-1]
append_garbage(tgv_newest)
rc, text, _, tgv_rest, _ = r.run(tgv, "tgv_restart", tgv_sets + ["run.end_time=1.0"], restart=tgv_src)
if rc != 0:
    show(text)
rep.check("tgv_restart_exit_code", rc, 0, 0, "equal")
skip_line = next((ln for ln in text.splitlines() if "skipping checkpoint" in ln), "")
print(f"tgv: {skip_line.strip()}")
rep.check("tgv_skip_names_file_and_reason",
          float(os.path.basename(tgv_newest) in skip_line and "data appended" in skip_line), 1.0, 0, "equal")


def last_row(run_dir):
    with open(os.path.join(run_dir, "history.csv")) as f:
        return f.read().splitlines()[-1]


rep.check("tgv_restart_last_history_row_bitwise", float(last_row(tgv_rest) == last_row(tgv_ref)), 1.0, 0, "equal")

# Restart with a changed geometry: the key is named, no program crashes.
refused("changed_grid", half_dir, ["fluid.grid=[32, 32, 16]"], "the scene has [32, 32, 16]", "fluid.grid")
refused("changed_spacing", half_dir, ["solid.spacing=0.06"], "the scene has 0.06 m", "solid.spacing")
rep.finish()
