#!/usr/bin/env python3
"""Moving boundary through the coupler (configs/verification/coupled_oscillating_sphere.toml):
an fsi-rigid sphere oscillating in a periodic box of fluid at rest.

Checks:
 - momentum: the fluid's final x-momentum ρ Q_x L_x equals −Σ F_ibm,x Δt over the windows
   (the immersed boundary is the only momentum source) within 1e-6 of the impulse scale;
 - smoothness: over the second period the IBM force is a sinusoid at the driving frequency
   (least-squares fit A sin ωt + B cos ωt + C) with an rms residual ≤ 2% of its amplitude, and
   no window-to-window jump above 5% of the amplitude (markers crossing cells leave no spikes);
 - slip: the rms marker slip after forcing stays below 5% of the peak body velocity.
Reported: the fitted force amplitude over the unbounded Stokes oscillating-sphere force
(Landau & Lifshitz §24 plus the enclosed fluid's inertia), which the periodic box changes."""
import csv
import math
import os
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a_ = args()
r = Runner(a_.root, a_.bin, a_.work)
rep = Report("coupled_oscillating_sphere", os.path.join(a_.work, "metrics.json"))
scene = r.scene("configs/verification/coupled_oscillating_sphere.toml")
with open(scene, "rb") as f:
    sc = tomllib.load(f)
rc, text, m, out, secs = r.run(scene, "run", timeout=600)
if rc != 0:
    print(text[-4000:])
rep.check("exit_code", rc, 0, 0, "equal")
rep.value("wall_s", secs)
v = (m or {}).get("values", {})
rows = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
t1 = np.array([float(x["t1"]) for x in rows])
dt = np.array([float(x["dt"]) for x in rows])
fx = np.array([float(x["fluid.ibm_force_x"]) for x in rows])
slip = np.array([float(x["fluid.slip_rms"]) for x in rows])
L = sc["fluid"]["length"][0]
rho, nu = sc["fluid"]["rho"], sc["fluid"]["nu"]
amp, freq = sc["solid"]["motion_amplitude"][0], sc["solid"]["motion_frequency"]
radius = sc["solid"]["shape"][0]["radius"]
w = 2 * math.pi * freq
u_peak = amp * w

# momentum
momentum = rho * v.get("fluid.flow_rate", float("nan")) * L
impulse = -float(np.sum(fx * dt))
scale = float(np.sum(np.abs(fx) * dt))
rep.value("fluid_momentum_x", momentum)
rep.value("minus_ibm_impulse_x", impulse)
rep.check("momentum_equals_ibm_impulse", momentum, impulse, 1e-6 * scale, "abs")

# smoothness over the second period
sel = (t1 > 1.0 / freq + 1e-9) & (dt > 0)
tt, ff = t1[sel] - 0.5 * dt[sel], fx[sel]  # window mid-times (the force is a window average)
A = np.column_stack([np.sin(w * tt), np.cos(w * tt), np.ones_like(tt)])
coef, *_ = np.linalg.lstsq(A, ff, rcond=None)
fit = A @ coef
amplitude = math.hypot(coef[0], coef[1])
rms = float(np.sqrt(np.mean((ff - fit) ** 2)))
jump = float(np.max(np.abs(np.diff(ff - fit))))
rep.value("force_amplitude_n", amplitude)
rep.check("force_fit_rms_over_amplitude", rms / amplitude, 0.02, 0, "at_most")
rep.check("force_max_jump_over_amplitude", jump / amplitude, 0.05, 0, "at_most")
rep.check("slip_rms_over_peak_velocity", float(np.max(slip[sel])) / u_peak, 0.05, 0, "at_most")

# unbounded Stokes oscillating sphere, U = u_peak cos ωt: drag amplitude with the Basset and
# added-mass terms, plus the inertia of the fluid the IBM moves inside the sphere
delta = math.sqrt(2 * nu / w)
mu = rho * nu
c_u = 6 * math.pi * mu * radius * (1 + radius / delta)
c_a = 3 * math.pi * radius ** 2 * math.sqrt(2 * mu * rho / w) * (1 + 2 * radius / (9 * delta)) \
    + (2.0 / 3.0) * math.pi * radius ** 3 * rho + (4.0 / 3.0) * math.pi * radius ** 3 * rho
stokes = u_peak * math.hypot(c_u, c_a * w)
rep.value("stokes_unbounded_amplitude_n", stokes)
rep.value("amplitude_over_stokes_unbounded", amplitude / stokes)
rep.finish()
