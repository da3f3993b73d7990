"""Runs ./fsi run for the durability tests with a hard time limit.

Open MPI 4.1's mpirun sometimes hangs (all its children already exited, zombies) or segfaults in
PMIx_server_finalize after it aborts a job because one program exited non-zero — the abnormal-exit
path of the MPMD launch, not the checks tested here. The launcher bounds that itself
(tools/fsi_launch.py: an mpirun still running 10 s after its programs ended is killed, a crash
is reported, the exit status comes from the programs' error lines), so a launcher that does not
end within the limit is a failure of the test (`launcher_ended`); it is then killed with its
whole job. What mpirun did is recorded as `mpirun_hung` / `mpirun_crashed` values (from the
launcher's report), visible in metrics.json and on stdout, while the checks on the programs' own
messages and outputs still decide."""
import os
import signal
import subprocess
import time

from fsi_testlib import ENV

MPIRUN_CRASH = "PMIx_server_finalize"  # mpirun's own crash after an abort
MPIRUN_HUNG = "(an Open MPI teardown hang); killing it"  # the launcher killed a hung mpirun


def mpirun_trouble(rep, tag, text, hung):
    """Records what mpirun did (values) and checks that the launcher itself ended in time."""
    rep.value(f"{tag}_mpirun_hung", float(MPIRUN_HUNG in text))
    rep.value(f"{tag}_mpirun_crashed", float(MPIRUN_CRASH in text or "mpirun of " in text and " ended by SIG" in text))
    rep.check(f"{tag}_launcher_ended", float(not hung), 1.0, 0, "equal")


def launch(runner, scene, out, sets=(), restart=None, timeout=120):
    """Returns (exit code, output text, seconds, whether the launcher had to be killed)."""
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
