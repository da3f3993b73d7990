#!/usr/bin/env python3
"""tools/fsi_bench.py on a stand-in benchmark whose figure takes the values 3, 1, 4, 1, 5 in its
five repeats (a counter file): the printed and recorded figure is the median (3) with min (1)
and max (5); each repeat's wall and CPU time are reported (the stand-in burns 0.2 s of CPU, so
the CPU figure must be >= 0.1 s); bench/RESULTS.md gets a block with /proc/loadavg before each
repeat and says whether the machine was loaded; --record with fewer than 5 repeats is refused."""
import argparse
import os
import re
import shutil
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("--root", required=True)
ap.add_argument("--work", required=True)
a = ap.parse_args()
shutil.rmtree(a.work, ignore_errors=True)
bench = os.path.join(a.work, "bench", "fake")
os.makedirs(bench)
open(os.path.join(a.work, "bench", "RESULTS.md"), "w").write("# results\n")
counter = os.path.join(a.work, "counter")
with open(os.path.join(bench, "run.sh"), "w") as f:
    f.write(f"""#!/bin/bash
set -e
n=$(cat {counter} 2>/dev/null || echo 0); echo $((n + 1)) > {counter}
vals=(3 1 4 1 5)
/usr/bin/python3 -c "import time; t = time.process_time(); exec('while time.process_time() - t < 0.2: pass')"
echo "fake_rate: ${{vals[$n]}} ops/s"
echo "fake_note: text"
""")
tool = os.path.join(a.root, "tools", "fsi_bench.py")
base = ["/usr/bin/python3", tool, "--root", a.work, "--bin", a.work]
failures = []

p = subprocess.run(base + ["fake", "--record"], capture_output=True, text=True)
out = p.stdout
print(out, p.stderr)
if p.returncode != 0:
    failures.append(f"exit {p.returncode}")
if not re.search(r"^fake_rate: 3 ops/s\s+\(1 \.\. 5 over 5\)$", out, re.M):
    failures.append("median/min/max of the figure not printed as 'fake_rate: 3 ops/s  (1 .. 5 over 5)'")
cpu = re.search(r"^cpu_time_per_repeat: (\S+) s", out, re.M)
wall = re.search(r"^wall_time_per_repeat: (\S+) s", out, re.M)
if not cpu or float(cpu.group(1)) < 0.1:
    failures.append("CPU time per repeat missing or below the 0.2 s the stand-in burns")
if not wall or float(wall.group(1)) < float(cpu.group(1) if cpu else 0) * 0.5:
    failures.append("wall time per repeat missing")
results = open(os.path.join(a.work, "bench", "RESULTS.md")).read()
if "| fake | `fake_rate` | 3 | 1 | 5 | ops/s |" not in results:
    failures.append("RESULTS.md row with median, min, max missing")
loads = re.search(r"^Load \(/proc/loadavg 1/5/15 min, before each repeat\): (.*)$", results, re.M)
if not loads or len(loads.group(1).split(";")) != 5:
    failures.append("RESULTS.md block does not record the load before each of the 5 repeats")
if "loaded machine" not in results and "idle before every repeat" not in results:
    failures.append("RESULTS.md block does not say whether the machine was loaded")

p = subprocess.run(base + ["fake", "--record", "--repeats", "3"], capture_output=True, text=True)
if p.returncode == 0 or "--repeats >= 5" not in p.stderr:
    failures.append("--record with 3 repeats was not refused with a reason")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
