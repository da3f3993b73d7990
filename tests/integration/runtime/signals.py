#!/usr/bin/env python3
"""Ctrl-C (SIGINT to the launcher's process group) and SIGTERM (what `timeout` sends) to ./fsi run
stop the whole MPI job within 10 s, say so in the terminal and run.log, exit 130 / 143, leave no
process behind, and the run restarts from its last complete checkpoint; MPMD and separate."""
import glob
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, Runner, args, finish, run_pids, wait_for  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_signals", os.path.join(a.work, "metrics.json"))
# without its [[verification]] checks (they are for 10 s at a 0.05 s window, not this long run)
text = open(r.scene("configs/verification/oscillator.toml")).read()
scene = os.path.join(a.work, "oscillator_long.toml")
with open(scene, "w") as f:
    f.write(text[:text.index("[[verification]]")])
WINDOW = 0.1
sets = ["run.end_time=1e5", f"coupling.window={WINDOW}", "checkpoint.every=50", "output.progress_interval=1"]


def complete_checkpoints(out):
    return sorted(d for d in glob.glob(os.path.join(out, "checkpoints", "window_*"))
                  if "." not in os.path.basename(d) and os.path.exists(os.path.join(d, "coupler.state")))


for launch in ("mpmd", "separate"):
    for sig, how in ((signal.SIGINT, "group"), (signal.SIGTERM, "launcher")):
        name = f"{launch}_{sig.name}"
        out = os.path.join(a.work, name)
        proc = subprocess.Popen(r.command(scene, out, sets, launch), env=ENV, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, start_new_session=True)
        got = wait_for(lambda: len(complete_checkpoints(out)) >= 1, 90)
        rep.check(f"{name}_checkpoint_before_signal", 1.0 if got else 0.0, 1.0, 0, "equal")
        t0 = time.time()
        if how == "group":
            os.killpg(proc.pid, sig)  # what Ctrl-C in a terminal does
        else:
            os.kill(proc.pid, sig)
        text = finish(proc, 30)
        elapsed = time.time() - t0
        print(f"--- {name}: exit {proc.returncode} after {elapsed:.1f} s\n" + "\n".join(text.splitlines()[-5:]))
        rep.check(f"{name}_exit_status", proc.returncode, 128 + int(sig), 0, "equal")
        rep.check(f"{name}_stopped_within_10s", elapsed, 10.0, 0, "at_most")
        rep.check(f"{name}_says_so", 1.0 if f"{sig.name} received" in text else 0.0, 1.0, 0, "equal")
        log = open(os.path.join(out, "run.log")).read() if os.path.exists(os.path.join(out, "run.log")) else ""
        rep.check(f"{name}_run_log_says_so", 1.0 if f"stopped by {sig.name}" in log else 0.0, 1.0, 0, "equal")
        rep.check(f"{name}_no_traceback", 0.0 if "Traceback" in text else 1.0, 1.0, 0, "equal")
        left = run_pids(out)
        rep.check(f"{name}_no_leftover_processes", len(left), 0, 0, "equal")
        for p in left:
            os.kill(p, signal.SIGKILL)
        # restartable: continue from the newest complete checkpoint for a few more windows
        cks = complete_checkpoints(out)
        if not cks:
            continue
        window = int(os.path.basename(cks[-1])[len("window_"):]) + 1  # the next window to run
        end = (window + 5) * WINDOW
        rc, text, m, _, _ = r.run(scene, name + "_restart", [s for s in sets if not s.startswith("run.end_time")]
                                  + [f"run.end_time={end}"], launch, restart=out)
        if rc != 0:
            print(text[-2000:])
        rep.check(f"{name}_restart_exit_code", rc, 0, 0, "equal")
        rep.check(f"{name}_restart_from_window", 1.0 if f"(window {window})" in text else 0.0, 1.0, 0, "equal")
rep.finish()
