#!/usr/bin/env python3
"""The launcher's supervision (tools/fsi_launch.py) on a stand-in MPMD job: an error line every
rank prints is shown once, and the program that printed it is named (not the first app of the
job). Naming by mpirun's rank report is covered by integration_runtime_faults.

Every wait is bounded when mpirun misbehaves after an abnormal exit (fake_mpirun.py, as Open
MPI's mpirun sometimes crashes or hangs in its PMIx teardown): an mpirun that hangs after its
programs ended is killed after a grace period (ORPHAN_GRACE_S, shortened here), a job that
outlives its first error line by FAIL_GRACE_S (shortened) is killed, one that crashes is reported, a leftover holder of mpirun's output is cut off (after DRAIN_S, shortened
here), and the exit status and message are still the failing program's (from its error line),
with no process left behind."""
import os
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, args  # noqa: E402

a = args()
sys.path.insert(0, os.path.join(a.root, "tools"))
import fsi_launch  # noqa: E402
from fsi_launch import Supervisor  # noqa: E402

os.makedirs(a.work, exist_ok=True)
rep = Report("runtime_supervisor", os.path.join(a.work, "metrics.json"))
log = os.path.join(a.work, "run.log")
open(log, "w").close()
# three ranks of one program print the same error and fail; a first app context runs fine
same = "echo 'fsi-fake f: peer failure: lost the coupler'; echo 'fsi-fake: error: dt too large'; exit 1"
cmd = ["mpirun", "--oversubscribe", "-np", "1", "sh", "-c", "sleep 2", ":", "-np", "3", "sh", "-c", same]
rc = Supervisor(log, ENV, [("first-app", 1), ("fsi-fake", 3)]).run([cmd], ["the MPMD launch"])
text = open(log).read()
print(text)
rep.check("exit_nonzero", rc, 1, 0, "at_least")
rep.check("error_shown_once", text.count("fsi-fake: error: dt too large\n"), 1, 0, "equal")
rep.check("peer_failure_shown_once", text.count("fsi-fake f: peer failure: lost the coupler\n"), 1, 0, "equal")
rep.check("names_failing_program", 1.0 if "fsi run: fsi-fake failed: error: dt too large" in text else 0.0, 1.0, 0,
          "equal")


def zombie(pid):
    """Killed and not yet reaped (an orphan waits for init to reap it): not running."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            stat = f.read()
        return stat[stat.rindex(b")") + 2:stat.rindex(b")") + 3] == b"Z"
    except (OSError, ValueError):
        return True


fake = [sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "fake_mpirun.py")]
# the launcher's grace periods (10 s and 5 s) shortened to keep the test short
GRACE, DRAIN, FAIL = 2.0, 2.0, 5.0  # as in the launcher: the orphan grace ends first
bound = {"hang": GRACE + 4.0, "segv": 4.0, "segv_early": 4.0, "holder": DRAIN + 4.0, "stuck": FAIL + 4.0}
# mode, program status, program lines, expected exit status, expected message parts
CASES = (
    ("hang", 1, ["fsi-fake: error: fsi-fake.dt = 0.01 s exceeds the stable limit"], 1,
     ["did not exit", "fsi run: fsi-fake failed: error: fsi-fake.dt = 0.01 s exceeds"]),
    ("hang", 0, ["fsi-fake: done"], 0, ["did not exit"]),
    ("segv", 3, ["fsi-fake: blow-up: NaN in the velocity at step 7"], 3,
     ["ended by SIGSEGV after its programs ended", "fsi run: fsi-fake failed: blow-up: NaN"]),
    ("segv", 4, ["fsi-fake f: peer failure: lost the coupler"], 4, ["ended by SIGSEGV", "exit status 4"]),
    ("segv", 0, ["fsi-fake: done"], 0, ["ended by SIGSEGV after its programs ended"]),
    ("segv_early", 0, ["fsi-fake: computing"], 5, ["ended by SIGSEGV while its programs ran", "exit status 5"]),
    ("holder", 1, ["fsi-fake: error: bad key"], 1, ["fsi run: fsi-fake failed: error: bad key"]),
    ("stuck", 3, ["fsi-fake: blow-up: NaN"], 3, ["did not end within 5 s of the first failure",
                                                   "fsi run: fsi-fake failed: blow-up: NaN"]),
)
for n, (mode, status, lines, want, needles) in enumerate(CASES):
    key = f"{mode}_{n}"
    log = os.path.join(a.work, f"{key}.log")
    open(log, "w").close()
    t0 = time.time()
    sup = Supervisor(log, ENV, [("fsi-fake", 1)])
    sup.orphan_grace, sup.drain, sup.fail_grace = GRACE, DRAIN, FAIL
    rc = sup.run([fake + [mode, str(status), *lines]], ["the MPMD launch"])
    elapsed = time.time() - t0
    text = open(log).read()
    print(f"--- {key}: exit {rc} after {elapsed:.1f} s\n{text}")
    rep.check(f"{key}_exit_status", rc, want, 0, "equal")
    rep.check(f"{key}_bounded_s", elapsed, bound[mode], 0, "at_most")
    for i, needle in enumerate(needles):
        rep.check(f"{key}_says_{i}", 1.0 if needle in text else 0.0, 1.0, 0, "equal")
    # a process SIGKILLed at the end takes a moment to die
    left = []
    for _ in range(20):
        left = [pid for pid in fsi_launch.session_pids({p.pid for p in sup.procs}) if not zombie(pid)]
        if not left:
            break
        time.sleep(0.1)
    rep.check(f"{key}_nothing_left", len(left), 0, 0, "equal")
    for pid in left:
        os.kill(pid, signal.SIGKILL)
rep.finish()
