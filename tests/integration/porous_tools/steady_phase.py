#!/usr/bin/python3
"""A phase that ends once its metric is steady ([[schedule]] steady_metric), in a real coupled run:
the demo scene reduced (32 × 16 × 16, window 0.01 s) with a rigid phase configured to 0.5 s that
ends early once fluid.permeability varies by at most 2% over 0.05 s, then an elastic phase
configured to 0.2 s that ends early too, a second watched phase (as the demo's), once the inflow's
flow rate (fixed by the inlet: steady as soon as the span is covered) varies by at most 1e-6 over
0.03 s, then 5 fracture windows (their configured length) and the end of the run moved forward:
- each phase ends at the first window edge where its criterion holds, recomputed from
  history.csv's column over that phase's rows by tools/steady_end.py (the criterion written
  again in Python, apart from the coupler's);
- the fracture phase keeps its configured length and the run ends that much earlier;
- restarts from a checkpoint before the first early end (window 19), between the two (window 24)
  and after both (window 29) end bit for bit like the uninterrupted run: the same switch windows,
  every history row the same.
usage: steady_phase.py --root SRC --bin BIN --work DIR"""
import csv
import os
import re
import shutil
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools"))
from fsi_testlib import Report, Runner, args  # noqa: E402
import porous_common as pc  # noqa: E402
from steady_end import first_steady  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("porous_steady_phase", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/porous_channel.toml")
window, span, tol = 0.01, 0.05, 0.02
rigid_max, elastic_max, fracture_len = 0.5, 0.2, 0.05
elastic_span, elastic_tol = 0.03, 1e-6
sets = ["fluid.grid=[32,16,16]", "solid.spacing=6.25e-3", "fluid.diffusion=implicit", f"fluid.dt={window}",
        f"coupling.window={window}",
        f"run.end_time={rigid_max + elastic_max + fracture_len}", f"schedule[1].start={rigid_max}",
        f"schedule[2].start={rigid_max + elastic_max}", "solid.shape[1].min=[0.025,-0.01875,0.0]",
        "output.fields_every=0", "checkpoint.every=5", "checkpoint.keep=100", "checkpoint.on_stop=false",
        'schedule[0].steady_metric="fluid.permeability"', f"schedule[0].steady_tolerance={tol}",
        f"schedule[0].steady_span={span}", 'schedule[1].steady_metric="fluid.channel_flow_rate"',
        f"schedule[1].steady_tolerance={elastic_tol}", f"schedule[1].steady_span={elastic_span}"]
rc, text, _, out, secs = r.run(scene, "run", sets)
if rc != 0:
    print(text[-3000:])
rep.check("exit_code", rc, 0, 0, "equal")
rep.value("run_seconds", secs)
h = pc.read_csv_columns(os.path.join(out, "history.csv"))
phase, t1, k = h["phase"], h["t1"], h["fluid.permeability"]
# The criterion from the recorded values: the first window n whose values from the newest one at
# or before t1[n] − span on (it included) vary by at most tol · k[n].
found = first_steady([float(x) for x in t1], [float(x) for x in k], tol, span)
expected = -1 if found is None else found
rep.value("steady_window_recomputed", expected)
switch = int(next((i for i, p in enumerate(phase) if p == 1), -1))
rep.check("steady_found_before_configured_end", int(0 <= expected and t1[expected] < rigid_max - 1e-12), 1, 0, "equal")
rep.check("rigid_ends_at_recomputed_window", switch, expected + 1, 0, "equal")
m = re.search(r"phase 'rigid' is steady \(fluid\.permeability varied by (\S+) <= (\S+) over", text)
rep.check("steady_end_reported", int(bool(m)), 1, 0, "equal")
t_switch = float(t1[expected]) if expected >= 0 else float("nan")
elastic, fracture = phase == 1, phase == 2
# The second watched phase: its watch starts with the phase, so the criterion runs over its rows.
q = h["fluid.channel_flow_rate"]
rows = [i for i, p in enumerate(phase) if p == 1]
found2 = first_steady([float(t1[i]) for i in rows], [float(q[i]) for i in rows], elastic_tol, elastic_span)
expected2 = -1 if found2 is None else rows[found2]
rep.value("elastic_steady_window_recomputed", expected2)
switch2 = int(next((i for i, p in enumerate(phase) if p == 2), -1))
rep.check("elastic_steady_before_configured_end",
          int(0 <= expected2 and t1[expected2] - t_switch < elastic_max - 1e-12), 1, 0, "equal")
rep.check("elastic_ends_at_recomputed_window", switch2, expected2 + 1, 0, "equal")
rep.check("elastic_steady_end_reported", int("phase 'elastic' is steady (fluid.channel_flow_rate varied by" in text), 1,
          0, "equal")
t_switch2 = float(t1[expected2]) if expected2 >= 0 else float("nan")
rep.check("fracture_keeps_its_length", int(fracture.sum()), round(fracture_len / window), 0, "equal")
rep.check("run_end_moved_forward", float(t1[-1]), t_switch2 + fracture_len, 1e-12, "abs")
rep.check("phases_in_order", int(all(phase[:switch] == 0) and all(phase[switch:][elastic[switch:]] == 1)
                                 and list(phase) == sorted(phase)), 1, 0, "equal")


# Restarts from one checkpoint before the first early end, one between the two and one after both:
# a copy of the run directory with only that checkpoint (the launcher continues from the newest
# complete one).
TIMING = ("compute_s_first", "compute_s_second", "wall_s")  # wall-clock columns differ run to run
for last in (19, 24, 29):
    src = os.path.join(a.work, f"from_{last}")
    shutil.copytree(out, src, ignore=shutil.ignore_patterns("control.sock"))
    for name in os.listdir(os.path.join(src, "checkpoints")):
        if name != f"window_{last:09d}":
            shutil.rmtree(os.path.join(src, "checkpoints", name))
    rc2, text2, _, out2, _ = r.run(scene, f"restarted_{last}", sets, restart=src)
    if rc2 != 0:
        print(text2[-3000:])
    rep.check(f"restart_{last}_exit_code", rc2, 0, 0, "equal")
    rep.check(f"restart_{last}_from_window", int(f"(window {last + 1})" in text2), 1, 0, "equal")
    with open(os.path.join(out, "history.csv")) as f1, open(os.path.join(out2, "history.csv")) as f2:
        a1, a2 = list(csv.reader(f1)), list(csv.reader(f2))
    keep = [i for i, c in enumerate(a1[0]) if c not in TIMING] if a1 else []
    same = rc2 == 0 and len(a1) == len(a2) and a1[:1] == a2[:1] and all(
        [x[i] for i in keep] == [y[i] for i in keep] for x, y in zip(a1[1:], a2[1:]))
    rep.check(f"restart_{last}_history_identical", int(same), 1, 0, "equal")
    for part in ("fluid", "solid"):
        with open(os.path.join(out, part, "window_metrics.csv")) as f1, \
                open(os.path.join(out2, part, "window_metrics.csv")) as f2:
            w1, w2 = list(csv.reader(f1)), list(csv.reader(f2))
        rep.check(f"restart_{last}_{part}_window_metrics_identical", int(rc2 == 0 and w1 == w2), 1, 0, "equal")
sys.exit(rep.finish())
