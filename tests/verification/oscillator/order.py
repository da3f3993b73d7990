#!/usr/bin/env python3
"""Order of accuracy of the partitioned oscillator vs window size (exact modal solution).
Implicit schemes converge to the monolithic trapezoid rule: observed order ~2. Explicit schemes
use lagged interface values: order ~1. Windows 0.1, 0.05, 0.025 s over 10 s."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args, value  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("oscillator_order", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/oscillator.toml")
# (windows, order range): explicit errors are larger, so their asymptotic range starts lower
implicit, explicit = [0.1, 0.05, 0.025], [0.02, 0.01, 0.005]
expect = {"serial-implicit": (implicit, 1.95, 2.05), "parallel-implicit": (implicit, 1.95, 2.05),
          "serial-explicit": (explicit, 0.9, 1.25), "parallel-explicit": (explicit, 0.9, 1.25)}
for scheme, (windows, lo, hi) in expect.items():
    errors = []
    for w in windows:
        rc, text, m, out, secs = r.run(scene, f"{scheme}_{w}", [f"coupling.scheme={scheme}", f"coupling.window={w}",
                                                                "verification.0.reference=1e9", "verification.1.reference=1e9"])
        if rc != 0:
            print(text[-3000:])
        rep.check(f"{scheme}_window_{w}_exit_code", rc, 0, 0, "equal")
        e = max(value(m, "mass1.error_max"), value(m, "mass2.error_max"))
        rep.value(f"{scheme}_window_{w}_error", e)
        rep.value(f"{scheme}_window_{w}_wall_s", secs)
        errors.append(e)
    orders = [math.log(errors[i] / errors[i + 1]) / math.log(windows[i] / windows[i + 1]) for i in range(2)]
    for i, o in enumerate(orders):
        rep.check(f"{scheme}_order_{windows[i]}_{windows[i + 1]}_min", o, lo, 0, "at_least")
        rep.check(f"{scheme}_order_{windows[i]}_{windows[i + 1]}_max", o, hi, 0, "at_most")
rep.finish()
