#!/usr/bin/env python3
"""What a user sees when a program fails: in both launch modes the failing participant's own
message reaches the terminal, the launcher names the program that failed (not always the
coupler), and an error every rank prints appears once. A participant that hangs before joining
MPI does not hang the launch: it ends within the registration timeout plus start-up, names the
hung program and leaves no process behind."""
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, Runner, args, finish, run_pids, wait_for  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_errors", os.path.join(a.work, "metrics.json"))

osc = r.scene("configs/verification/oscillator.toml")
block = r.scene("configs/verification/coupled_startup_free_block.toml")
# a coupled participant's stable-limit check runs before the start, naming the program
rc, text, _, out, _ = r.run(block, "coupled_dt", ["solid.dt=0.01"])
print(f"--- coupled_dt: exit {rc}\n{text.strip()[-400:]}")
rep.check("coupled_dt_refused", rc, 1, 0, "equal")
rep.check("coupled_dt_own_message", 1.0 if re.search(r"fsi-solid: error: solid.dt = 0.01 s exceeds the stable limit",
                                                     text) else 0.0, 1.0, 0, "equal")
rep.check("coupled_dt_no_output_dir", 0.0 if os.path.exists(out) else 1.0, 1.0, 0, "equal")

# a participant's own error at run time: the solid cannot restore a checkpoint written for
# another spacing (in an MPMD job its message used to be lost while MPI_Finalize waited for the
# other programs)
rc, text, _, src, _ = r.run(block, "block_source", ["run.end_time=0.1", "checkpoint.on_stop=true"])
rep.check("block_source_exit_code", rc, 0, 0, "equal")
for launch in ("mpmd", "separate"):
    name = f"{launch}_participant_error"
    rc, text, _, out, secs = r.run(block, name, ["run.end_time=0.2", "solid.spacing=0.04"], launch, restart=src,
                                   timeout=120)
    lines = text.splitlines()
    own = [ln for ln in lines if ln.startswith("fsi-solid: error: ")]
    print(f"--- {name}: exit {rc} in {secs:.1f} s\n" + "\n".join(lines[-12:]))
    # the solid's user-error status, also when mpirun hangs or crashes after the abort
    rep.check(f"{name}_exit_status_user_error", rc, 1, 0, "equal")
    rep.check(f"{name}_own_message_shown", len(own), 1, 0, "at_least")
    rep.check(f"{name}_each_error_once", max([lines.count(x) for x in own] or [0]), 1, 0, "equal")
    blame = [ln for ln in lines if ln.startswith("fsi run: ") and "(exit status" in ln]
    rep.check(f"{name}_launcher_names_solid", 1.0 if blame and blame[-1].startswith("fsi run: fsi-solid") else 0.0,
              1.0, 0, "equal")

# a participant that never reaches MPI_Init (stopped right after it starts)
for launch in ("mpmd", "separate"):
    name = f"{launch}_hung_before_mpi"
    out = os.path.join(a.work, name)
    proc = subprocess.Popen(r.command(osc, out, ["run.end_time=1e5", "coupling.window=0.1",
                                                 "run.register_timeout=2"], launch),
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    stopped = []

    def stop_mass1():
        for pid in os.listdir("/proc"):
            if not pid.isdigit():
                continue
            try:
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    argv = f.read().split(b"\0")
            except OSError:
                continue
            if argv[0].endswith(b"fsi-oscillator") and out.encode() in argv[1] and b"mass1" in argv:
                os.kill(int(pid), signal.SIGSTOP)
                stopped.append(int(pid))
                return True
        return False

    wait_for(stop_mass1, 60, step=0.002)
    threads = -1
    if stopped:
        with open(f"/proc/{stopped[0]}/status") as f:
            threads = int(next(ln for ln in f if ln.startswith("Threads:")).split()[1])
    rep.check(f"{name}_participant_stopped", 1.0 if stopped else 0.0, 1.0, 0, "equal")
    rep.value(f"{name}_threads_when_stopped", threads)  # 1: before MPI_Init
    t0 = time.time()
    text = finish(proc, 60)
    secs = time.time() - t0
    print(f"--- {name}: exit {proc.returncode} after {secs:.1f} s\n" + "\n".join(text.splitlines()[-6:]))
    rep.check(f"{name}_exit_nonzero", proc.returncode if proc.returncode is not None else 0, 1, 0, "at_least")
    rep.check(f"{name}_ends_within_30s", secs, 30.0, 0, "at_most")
    blame = [ln for ln in text.splitlines() if ln.startswith("fsi run: ") and "(exit status" in ln]
    rep.check(f"{name}_names_hung_program",
              1.0 if blame and "participant 'mass1'" in blame[-1].split(" failed")[0] else 0.0, 1.0, 0, "equal")
    left = run_pids(out)
    rep.check(f"{name}_no_leftover_processes", len(left), 0, 0, "equal")
    for p in left:
        os.kill(p, signal.SIGKILL)
rep.finish()
