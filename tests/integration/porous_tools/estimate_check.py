#!/usr/bin/python3
"""The run-time estimate (tools/fsi_estimate.py) against a measured run: the demo scene at its own
resolution (64 × 32 × 32, ~11k particles) cut to its first 12 windows (rigid 4, elastic 4,
fracture 4), run through ./fsi run. (Not the 32 × 16 × 16 grid of the other reduced tests: there
the fluid's arrays sit in cache and a cell step costs 0.37× what it costs from 64 × 32 × 32 up, the
regime the per-unit costs were measured in; the model over-estimates such toy grids ~3×.)
- ./fsi run prints the one-line estimate ("estimate: 24 windows, ...") before it launches;
- the model's counts against the run's: particles (the solid fraction 1 - φ of the block plus
  the ghost layer) against fsi-solid's own count within 15% (the generator reaches φ within
  0.01 and removes loose clusters), IBM markers against the fluid's count within 25%, substeps
  per moving window against history.csv's within 25%
  (the stable step's scaling Δ_s √(ρ_s/E) with one measured constant);
- the measured wall time per window of every phase (history.csv wall_s, mean over the phase's
  windows but the run's first, which carries the one-time set-up) is within a factor 3 of the
  estimate at the load average right after the run, both ways. Why 3: the per-unit costs were
  measured on this 2-core machine while 4 agents shared it (load 5-10); scaled by the load, the
  demo, its explicit and 48^3 variants, the 96^3 rigid run and the seed scene came out 0.64-1.16
  of the estimate per phase (bench/RESULTS.md, "Run-time estimate"). But the load average is a
  lagging, 1-minute picture, and it does not see a slower host: CI's run of 2026-12-21 (load 1.1
  per core) took 1.2-1.4x the idle machine's time per window in every phase (1.78-2.32 of that
  day's estimate; the estimate's load power, 2/3 since, makes the idle machine 0.92-1.07).
- the machine's speed cancels in the ratio of two phases' costs per window: elastic/rigid and
  fracture/elastic, measured over estimated, within a factor 1.75 both ways (CI's run above: 0.92
  and 1.31; idle here 0.89 and 1.16). Together they catch a wrong term (a phase that pays for a
  solid it does not step, ~8x; a substep count off by a power of E or Delta_s; a cost per cell for
  the wrong diffusion kind, 7x).
usage: estimate_check.py --root SRC --bin BIN --work DIR"""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools"))
from fsi_testlib import Report, Runner, args  # noqa: E402
import fsi_estimate  # noqa: E402
import porous_common as pc  # noqa: E402

FACTOR = 3.0          # measured / estimated per window, each phase
PHASE_FACTOR = 1.75   # (measured / estimated) of one phase over the previous phase's

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("porous_estimate_check", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/porous_channel.toml")
sets = ["run.end_time=0.06", "schedule[1].start=0.02", "schedule[2].start=0.04", "output.fields_every=0",
        "checkpoint.every=0"]
rc, text, _, out, secs = r.run(scene, "run", sets)
if rc != 0:
    print(text[-3000:])
rep.check("exit_code", rc, 0, 0, "equal")
rep.value("run_seconds", secs)
line = re.search(r"^estimate: (?:at most )?(\d+) windows, .*$", text, re.M)
print(line.group(0) if line else "no estimate line in the output")
rep.check("estimate_printed", 1.0 if line else 0.0, 1.0, 0, "equal")
rep.check("estimate_windows", int(line.group(1)) if line else -1, 12, 0, "equal")

resolved = pc.load_scene(out)
est = fsi_estimate.estimate(resolved)
n = int(re.search(r"fsi-solid: coupled, (\d+) particles", text).group(1))
rep.check("particles_model", est["particles"], n, 0.15, "rel")
h = pc.read_csv_columns(os.path.join(out, "history.csv"))
moving = h["phase"] >= 1
rep.check("markers_model", est["markers"], float(h["fluid.markers"][0]), 0.25, "rel")
rep.check("substeps_model", float(est["phases"][1]["substeps"]), float(h["substeps_second"][moving].mean()), 0.25,
          "rel")
rows = fsi_estimate.check(out)
for name, windows, meas, predicted, ratio in rows:
    print(f"{name}: {windows} windows, measured {meas:.4g} s/window, estimated {predicted:.4g} s/window "
          f"(ratio {ratio:.2f})")
    rep.value(f"{name}_measured_s_per_window", meas)
    rep.value(f"{name}_estimated_s_per_window", predicted)
    rep.check(f"{name}_measured_over_estimated_max", ratio, FACTOR, 0, "at_most")
    rep.check(f"{name}_measured_over_estimated_min", ratio, 1.0 / FACTOR, 0, "at_least")
rep.check("phases_checked", len(rows), 3, 0, "equal")
for (before, _, _, _, r0), (after, _, _, _, r1) in zip(rows, rows[1:]):
    print(f"{after}/{before}: measured over estimated {r1 / r0:.2f}")
    rep.check(f"{after}_over_{before}_max", r1 / r0, PHASE_FACTOR, 0, "at_most")
    rep.check(f"{after}_over_{before}_min", r1 / r0, 1.0 / PHASE_FACTOR, 0, "at_least")
rep.finish()
