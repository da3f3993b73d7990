#!/usr/bin/env python3
"""A stand-in for an mpirun that misbehaves after its program ended, as Open MPI's sometimes
does after abnormal exits (tests/integration/runtime/supervisor.py):
  fake_mpirun.py MODE STATUS LINE...
starts one "program" (in its own process group, in mpirun's session, like mpirun) that prints
the LINEs and exits with STATUS, forwards its output, then, by MODE:
  hang         never exits (and ignores SIGTERM);
  segv         dies by SIGSEGV;
  segv_early   dies by SIGSEGV while the program still runs (the program sleeps instead of exiting);
  holder       exits with STATUS, leaving a process that keeps mpirun's output open;
  stuck        never exits, and a second "rank" (ignoring SIGTERM) stays stuck in its teardown."""
import os
import signal
import subprocess
import sys
import time

mode, status, lines = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
body = "".join(f"print({ln!r}, flush=True)\n" for ln in lines)
# a program runs a little while (the launcher sees it), then ends with STATUS
body += "import time; time.sleep(300 if %r == 'segv_early' else 0.6)\n" % mode + f"raise SystemExit({status})\n"
prog = subprocess.Popen([sys.executable, "-c", body], process_group=0)
if mode == "stuck":
    subprocess.Popen([sys.executable, "-c", "import signal, time; signal.signal(signal.SIGTERM, signal.SIG_IGN); "
                      "time.sleep(300)"], process_group=0)
if mode == "segv_early":
    time.sleep(1.0)
    os.kill(os.getpid(), signal.SIGSEGV)
prog.wait()
if mode in ("hang", "stuck"):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    while True:
        time.sleep(1)
if mode == "segv":
    os.kill(os.getpid(), signal.SIGSEGV)
if mode == "holder":
    subprocess.Popen([sys.executable, "-c", "import time; time.sleep(300)"], process_group=0)
sys.exit(status)  # as mpirun: the program's status
