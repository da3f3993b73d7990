#!/usr/bin/env python3
"""The launcher's supervision (tools/fsi_launch.py) on a stand-in MPMD job: an error line every
rank prints is shown once, and the program that printed it is named (not the first app of the
job). Naming by mpirun's rank report is covered by integration_runtime_faults."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, args  # noqa: E402

a = args()
sys.path.insert(0, os.path.join(a.root, "tools"))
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
rep.finish()
