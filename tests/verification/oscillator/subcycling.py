#!/usr/bin/env python3
"""Sub-cycling: mass 1 takes k substeps per window (serial-implicit). Checks the number of
substeps (k per window, exactly) and the error against the exact modal solution: refining only
mass 1 must lower the error monotonically with k (mass 1 carries the fast mode), but not below
the error of the run where both masses take the same k substeps (mass 2 and the window-level
interpolation of the coupling force stay coarse)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args, value  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("oscillator_subcycling", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/oscillator.toml")
window, t_end = 0.05, 10.0
windows = round(t_end / window)
errors = {}
for k in (1, 4, 16):
    rc, text, m, out, secs = r.run(scene, f"k{k}", [f"coupling.substeps_second={k}", f"coupling.window={window}"])
    if rc != 0:
        print(text[-3000:])
    rep.check(f"k{k}_exit_code", rc, 0, 0, "equal")
    rep.check(f"k{k}_substeps_mass1", value(m, "coupler.substeps_mass1"), windows * k, 0, "equal")
    rep.check(f"k{k}_substeps_mass2", value(m, "coupler.substeps_mass2"), windows, 0, "equal")
    errors[k] = max(value(m, "mass1.error_max"), value(m, "mass2.error_max"))
    rep.value(f"k{k}_error", errors[k])
    rep.value(f"k{k}_wall_s", secs)
rep.check("k4_error_below_k1", errors[4], errors[1], 0, "at_most")
rep.check("k16_error_below_k4", errors[16], errors[4], 0, "at_most")
for k in (4, 16):
    rc, text, m, out, secs = r.run(scene, f"both_k{k}", [f"coupling.substeps_second={k}",
                                                         f"coupling.substeps_first={k}", f"coupling.window={window}"])
    rep.check(f"both_k{k}_exit_code", rc, 0, 0, "equal")
    both = max(value(m, "mass1.error_max"), value(m, "mass2.error_max"))
    rep.value(f"both_k{k}_error", both)
    rep.check(f"k{k}_error_not_below_both_refined", errors[k], both, 0, "at_least")
rep.finish()
