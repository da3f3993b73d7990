#!/usr/bin/env python3
"""A full disk (issue 9, "Nothing lost"): the output directory is a tiny tmpfs mounted for the
test. Three cases:
  (a) full before the run starts: the launcher says in one line which file it cannot write and
      leaves no half-made run directory;
  (b) full in the middle of a run (the oscillator scene, history.csv and the trajectories grow
      every window, checkpoints every 50 windows): the run ends non-zero with a line naming the
      file and "No space left on device", every CSV holds complete rows only, no temporary file
      or partial checkpoint stays behind, no traceback, no hang;
  (c) a checkpoint that does not fit (coupled fluid + solid, whose checkpoint files are larger
      than the room left): the run ends non-zero naming the checkpoint file, and the partial
      checkpoint directory is removed.
Mounting needs root (CAP_SYS_ADMIN): where it is impossible the test is reported as skipped (in
metrics.json and on stdout; ctest shows it as skipped), never as passed."""
import csv
import glob
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402
from launch import launch, mpirun_trouble, program_crashed  # noqa: E402

a = args()
mnt = os.path.join(a.work, "tiny")
subprocess.run(["umount", mnt], capture_output=True)  # left mounted by an interrupted earlier run
r = Runner(a.root, a.bin, a.work)
rep = Report("durability_disk_full", os.path.join(a.work, "metrics.json"))
os.makedirs(mnt, exist_ok=True)


def mount(size):
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size},mode=0755", "tmpfs", mnt],
                          capture_output=True, text=True)


def umount():
    subprocess.run(["umount", mnt], capture_output=True)


probe = mount("64k")
if probe.returncode != 0:
    rep.skip("cannot mount a tmpfs as the output directory (needs root with CAP_SYS_ADMIN): "
             + (probe.stderr.strip() or f"mount exited {probe.returncode}"))
umount()


def leftovers(root):
    """Temporary files and partial checkpoints under root."""
    found = []
    for dirpath, dirnames, filenames in os.walk(root):
        for n in dirnames + filenames:
            if ".tmp" in n or n.endswith(".partial"):
                found.append(os.path.join(dirpath, n))
    return found


def broken_csv_rows(root):
    """Rows of every CSV under root that are not complete (wrong field count, no final newline)."""
    bad = 0
    for path in glob.glob(os.path.join(root, "**", "*.csv"), recursive=True):
        data = open(path).read()
        if data and not data.endswith("\n"):
            bad += 1
        rows = list(csv.reader(data.splitlines()))
        if rows:
            bad += sum(1 for row in rows[1:] if len(row) != len(rows[0]))
    return bad


def reason_line(text, where):
    return next((ln for ln in text.splitlines() if "No space left on device" in ln and where in ln), "")


osc = r.scene("configs/verification/oscillator.toml")
try:
    # (a) nothing fits: a filler takes the whole filesystem
    mount("64k")
    try:
        with open(os.path.join(mnt, "filler"), "wb") as f:
            f.write(b"x" * (1 << 20))
    except OSError:
        pass
    out = os.path.join(mnt, "run")
    rc, text, _, _ = launch(r, osc, out, [])
    # the first file the launcher writes there (its run-directory mark, then scene.toml)
    line = reason_line(text, "fsi run: cannot write " + out + os.sep)
    print(f"(a) exit {rc}: {line}")
    rep.check("a_exit_code_nonzero", float(rc != 0), 1.0, 0, "equal")
    rep.check("a_one_line_reason", float(bool(line)), 1.0, 0, "equal")
    rep.check("a_no_traceback", float("Traceback" not in text), 1.0, 0, "equal")
    rep.check("a_no_half_made_run_directory", float(not os.path.exists(out)), 1.0, 0, "equal")
    umount()

    # (b) the disk fills during the run
    mount("96k")
    out = os.path.join(mnt, "run")
    rc, text, secs, hung = launch(r, osc, out, ["run.end_time=2000", "checkpoint.every=50",
                                                "output.progress_interval=0.5"])
    mpirun_trouble(rep, "b", text, hung)
    line = reason_line(text, mnt)
    print(f"(b) exit {rc} after {secs:.1f} s: {line}")
    if not line:
        print("\n".join(text.splitlines()[-30:]))
    rep.value("b_seconds", secs)
    rep.check("b_exit_code_nonzero", float(rc != 0), 1.0, 0, "equal")
    rep.check("b_reason_names_file", float(bool(line)), 1.0, 0, "equal")
    rep.check("b_no_traceback_or_program_crash", float(not program_crashed(text)), 1.0, 0, "equal")
    rep.check("b_incomplete_csv_rows", broken_csv_rows(out), 0, 0, "equal")
    left = leftovers(mnt)
    print(f"(b) leftovers: {left}")
    rep.check("b_temporaries_left", len(left), 0, 0, "equal")
    rows = sum(1 for _ in open(os.path.join(out, "history.csv"))) - 1 if os.path.exists(os.path.join(out, "history.csv")) else 0
    rep.value("b_history_rows_kept", rows)
    umount()

    # (c) the first checkpoint does not fit
    mount("96k")
    out = os.path.join(mnt, "run")
    coupled = r.scene("configs/verification/coupled_poiseuille_block.toml")
    rc, text, secs, hung = launch(r, coupled, out, ["checkpoint.every=5", "run.end_time=0.5"])
    mpirun_trouble(rep, "c", text, hung)
    # HDF5 does not pass the system's reason on: its writer says "disk full?" instead
    line = next((ln for ln in text.splitlines() if "checkpoints" in ln and "error" in ln and
                 ("No space left on device" in ln or "disk full" in ln)), "")
    print(f"(c) exit {rc} after {secs:.1f} s: {line}")
    if not line:
        print("\n".join(text.splitlines()[-30:]))
    rep.check("c_exit_code_nonzero", float(rc != 0), 1.0, 0, "equal")
    rep.check("c_reason_names_checkpoint_file", float(bool(line)), 1.0, 0, "equal")
    rep.check("c_no_traceback_or_program_crash", float(not program_crashed(text)), 1.0, 0, "equal")
    left = leftovers(mnt)
    print(f"(c) leftovers: {left}")
    rep.check("c_temporaries_left", len(left), 0, 0, "equal")
    rep.check("c_no_complete_checkpoint_claimed",
              len(glob.glob(os.path.join(out, "checkpoints", "window_*", "manifest.sha256"))), 0, 0, "equal")
finally:
    umount()
rep.finish()
