#!/usr/bin/env python3
"""Faults through the whole stack: killing either participant or the coupler mid-run makes the
rest exit within 10 s with a clear message and a non-zero status, in MPMD and separate launches."""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, Runner, args, finish, pids_of  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_faults", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/oscillator.toml")
# a long run: ~1e6 windows, so it is surely mid-run when killed
sets = ["run.end_time=1e5", "coupling.window=0.1", "run.peer_timeout=3", "output.progress_interval=1"]


for launch in ("mpmd", "separate"):
    for victim in ("fsi-coupler", "mass1", "mass2"):
        name = f"{launch}_kill_{victim}"
        out = os.path.join(a.work, name)
        proc = subprocess.Popen(r.command(scene, out, sets, launch), env=ENV, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, start_new_session=True)
        # wait until the run is going (progress lines appear in the log)
        log = os.path.join(out, "run.log")
        deadline = time.time() + 60
        while time.time() < deadline and not (os.path.exists(log) and "[coupler] t =" in open(log).read()):
            time.sleep(0.2)
        if victim == "fsi-coupler":
            targets = pids_of("fsi-coupler", out)
        else:
            targets = [p for p in pids_of("fsi-oscillator", out)
                       if f"--name {victim}" in open(f"/proc/{p}/cmdline").read().replace("\0", " ")]
        rep.check(f"{name}_victim_found", len(targets), 1, 0, "equal")
        t_kill = time.time()
        for p in targets:
            os.kill(p, signal.SIGKILL)
        text = finish(proc, 30)
        elapsed = time.time() - t_kill
        tail = "\n".join(text.splitlines()[-8:])
        print(f"--- {name}: exit {proc.returncode} after {elapsed:.1f} s\n{tail}")
        rep.check(f"{name}_exit_nonzero", proc.returncode, 1, 0, "at_least")
        rep.check(f"{name}_exit_within_10s", elapsed, 10.0, 0, "at_most")
        blame = [ln for ln in text.splitlines() if ln.startswith("fsi run: ") and "(exit status" in ln]
        named = victim if victim == "fsi-coupler" else f"participant '{victim}'"
        rep.check(f"{name}_names_victim", 1.0 if blame and named in blame[-1].split(" failed")[0] else 0.0, 1.0, 0, "equal")
        leftovers = pids_of("fsi-", out)
        rep.check(f"{name}_no_leftover_processes", len(leftovers), 0, 0, "equal")
        for p in leftovers:
            os.kill(p, signal.SIGKILL)
rep.finish()
