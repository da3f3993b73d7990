#!/usr/bin/env python3
"""A light mass on a stiff coupling spring with a large window: serial-explicit coupling is
unstable; the blow-up must be detected and reported with a clear message (non-zero exit), while
serial-implicit with Aitken or IQN-ILS stays stable and accurate. Reports the mean iterations per
window for constant relaxation, Aitken and IQN-ILS (IQN-ILS must need the fewest)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args, value  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("oscillator_stability", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/oscillator_stiff.toml")
rc, text, m, out, _ = r.run(scene, "explicit", ["coupling.scheme=serial-explicit"])
rep.check("explicit_exit_code_nonzero", rc, 1, 0, "at_least")
rep.check("explicit_reports_blowup", 1.0 if "blow-up" in text.lower() else 0.0, 1.0, 0, "equal")
rep.check("explicit_no_metrics_claiming_pass", 0.0 if (m and m.get("passed")) else 1.0, 1.0, 0, "equal")
print("\n".join(l for l in text.splitlines() if "blow" in l.lower())[:2000])
iters = {}
for method in ("constant", "aitken", "iqn-ils"):
    rc, text, m, out, secs = r.run(scene, method, ["coupling.scheme=serial-implicit",
                                                   f"coupling.acceleration.method={method}"])
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{method}_exit_code", rc, 0, 0, "equal")
    rep.check(f"{method}_passed_accuracy_checks", 1.0 if (m and m["passed"]) else 0.0, 1.0, 0, "equal")
    iters[method] = value(m, "coupler.iterations_mean")
    rep.value(f"{method}_iterations_mean", iters[method])
    rep.value(f"{method}_iterations_max", value(m, "coupler.iterations_max"))
    rep.value(f"{method}_wall_s", secs)
# a window that does not converge fails loudly, unless the scene accepts it explicitly
rc, text, m, out, _ = r.run(scene, "unconverged", ["coupling.acceleration.method=aitken",
                                                   "coupling.convergence.max_iterations=2"])
rep.check("unconverged_exit_code_nonzero", rc, 1, 0, "at_least")
rep.check("unconverged_reports_window", 1.0 if "did not converge" in text else 0.0, 1.0, 0, "equal")
# (on the base oscillator: a stiff system with truncated iterations is not stable)
rc, text, m, out, _ = r.run(r.scene("configs/verification/oscillator.toml"), "unconverged_accepted",
                            ["coupling.acceleration.method=aitken",
                                                            "coupling.convergence.max_iterations=2",
                                                            "coupling.continue_unconverged=true",
                                                            "verification.0.reference=1e9",
                                                            "verification.1.reference=1e9"])
rep.check("unconverged_accepted_exit_code", rc, 0, 0, "equal")
rep.check("unconverged_accepted_windows_flagged", value(m, "coupler.unconverged_windows"), 1, 0, "at_least")
rep.check("iqn_fewer_iterations_than_aitken", iters["iqn-ils"], iters["aitken"], 0, "at_most")
rep.check("aitken_fewer_iterations_than_constant", iters["aitken"], iters["constant"], 0, "at_most")
rep.finish()
