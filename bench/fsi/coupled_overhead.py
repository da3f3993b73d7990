#!/usr/bin/env python3
"""Share of a coupled window spent outside the programs' compute (issue 7,
`fsi_coupling_overhead_percent`): runs a two-way FSI scene (fsi-fluid's immersed boundary with an
fsi-rigid body, serial-explicit, one fluid step per window) through ./fsi run and reads the
coupler's time breakdown (run.log): compute of each participant, and "exchange + coupler" = the
window loop's wall time minus the participants' compute (ZeroMQ transfers, the coupler's data
handling, waiting on the launcher's processes). Wall clock; one run per call (./fsi bench repeats).

Usage: coupled_overhead.py ROOT BIN WORK LABEL SCENE [--set key=value ...]
Prints `fsi_coupling_overhead_percent_LABEL`, `fsi_coupled_fluid_percent_LABEL`,
`fsi_coupled_solid_percent_LABEL`, `fsi_coupled_window_ms_LABEL` and `fsi_coupled_windows_LABEL`
(no suffix when LABEL is empty)."""
import os
import re
import subprocess
import sys

BREAKDOWN = re.compile(r"time breakdown over (\d+) windows \(([\d.]+) s wall in the loop")
SHARE = re.compile(r"^\s*(compute (\S+)|exchange \+ coupler)\s+([\d.]+) s \(\s*([\d.]+)%\)", re.M)


def main():
    root, bindir, work, label, scene = sys.argv[1:6]
    sets = []
    for s in sys.argv[6:]:
        if s != "--set":
            sets += ["--set", s]
    out = os.path.join(work, label or "run")
    sfx = f"_{label}" if label else ""
    cmd = [sys.executable, os.path.join(root, "tools", "fsi_run.py"), "--bin", bindir,
           os.path.join(root, scene), "--out", out, "--force"] + sets
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"coupled_overhead: {scene} failed (exit {proc.returncode}):\n{(proc.stdout + proc.stderr)[-3000:]}")
    log = open(os.path.join(out, "run.log")).read()
    head = BREAKDOWN.search(log)
    if not head:
        sys.exit(f"coupled_overhead: no coupler time breakdown in {out}/run.log")
    windows, loop = int(head.group(1)), float(head.group(2))
    for m in SHARE.finditer(log[head.end():]):
        name = m.group(2) or "overhead"
        pct = float(m.group(4))
        if name == "overhead":
            print(f"fsi_coupling_overhead_percent{sfx}: {pct:.2f} %")
        else:
            print(f"fsi_coupled_{name}_percent{sfx}: {pct:.2f} %")
    print(f"fsi_coupled_window_ms{sfx}: {1e3 * loop / max(windows, 1):.3f} ms")
    print(f"fsi_coupled_windows{sfx}: {windows} windows")


if __name__ == "__main__":
    main()
