"""Runs ./fsi run for the durability tests with a hard time limit.

Open MPI 4.1's mpirun sometimes hangs (all its children already exited, zombies) or segfaults in
PMIx_server_finalize after it aborts a job because one program exited non-zero — the abnormal-exit
path of the MPMD launch, not the checks tested here. A hung launch is killed (its whole process
group) and reported as `mpirun_hung` / `mpirun_crashed` values, so it is visible in metrics.json
and on stdout, while the checks on the programs' own messages and outputs still decide."""
import os
import signal
import subprocess
import time

from fsi_testlib import ENV

MPIRUN_CRASH = "PMIx_server_finalize"  # mpirun's own crash after an abort


def launch(runner, scene, out, sets=(), restart=None, timeout=120):
    """Returns (exit code, output text, seconds, hung)."""
    cmd = runner.command(scene, out, sets, restart=restart)
    t0 = time.time()
    proc = subprocess.Popen(cmd, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    hung = False
    try:
        text, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        hung = True
        kill_group(proc.pid)
        text, _ = proc.communicate()
    # mpirun runs in its own session (the launcher starts it so): find and end it too
    for pid in pids_with(out):
        kill_group(pid)
    return proc.returncode if not hung else -9, text, time.time() - t0, hung


def kill_group(pid):
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def pids_with(text):
    """Processes whose command line mentions `text` (the run's output directory)."""
    found = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/cmdline", "rb") as f:
                if text.encode() in f.read():
                    found.append(int(d))
        except OSError:
            pass
    return found


def program_crashed(text):
    """A poroFSI program (not mpirun) ended on a signal."""
    lines = text.splitlines()
    return any(("signal" in ln and "fsi-" in ln and "exited" in ln) or "Traceback" in ln or "exited on signal" in ln for ln in lines) or (
        "Segmentation fault" in text and MPIRUN_CRASH not in text)
