#!/usr/bin/env python3
"""A free solid cube in a channel starting up from rest (configs/verification/
coupled_startup_free_block.toml): the tractions are the solid's only external forces.
 - momentum balance: solid.momentum = solid.impulse (Σ_windows Δt Σ_h t_h A_h) to 1e-12 relative
   (the force density t A / V on each marker particle, velocity Verlet and pairwise bond forces
   conserve momentum), for serial-explicit and serial-implicit with IQN-ILS (every window repeated
   at least once: min_iterations = 2, so the in-memory restore must reset impulse and velocities);
 - the impulse equals the analytic one from the start-up series solution evaluated at the same
   markers and window ends within 1 % (fluid discretisation, 16 cells across, 1 step per window; measured 0.12 %).
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "integration", "coupled"))
from fsi_testlib import Report, Runner, args  # noqa: E402
import interface_csv  # noqa: E402
import tomllib  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_startup_momentum", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/coupled_startup_free_block.toml")


def du_dy(y, t, G, mu, nu, h, terms=400):
    """∂u/∂y of the start-up from rest: G/(2μ)(h − 2y) − Σ_{n odd} 4Gh/(μπ²n²) cos(nπy/h) e^{−n²π²νt/h²}."""
    s = G / (2 * mu) * (h - 2 * y)
    for n in range(1, 2 * terms, 2):
        s -= 4 * G * h / (mu * math.pi ** 2 * n ** 2) * math.cos(n * math.pi * y / h) * \
            math.exp(-n * n * math.pi ** 2 * nu * t / (h * h))
    return s


for scheme in ("serial-explicit", "serial-implicit"):
    tag = scheme.split("-")[1]
    sets = [f"coupling.scheme=\"{scheme}\"", "coupling.convergence.min_iterations=2"]
    if tag == "implicit":  # IQN-ILS on the marker positions and velocities (the scene's accelerated_fields)
        sets += ["coupling.acceleration.method=\"iqn-ils\"", "coupling.convergence.relative=1e-8"]
    rc, text, m, out, secs = r.run(scene, tag, sets)
    if rc != 0:
        print(text[-3000:])
    rep.check(f"{tag}_exit_code", rc, 0, 0, "equal")
    rep.value(f"{tag}_wall_s", secs)
    v = (m or {}).get("values", {})
    imp = [v.get(f"solid.impulse_{c}", float("nan")) for c in "xyz"]
    mom = [v.get(f"solid.momentum_{c}", float("nan")) for c in "xyz"]
    rep.value(f"{tag}_impulse_x", imp[0])
    rep.check(f"{tag}_momentum_equals_impulse", math.dist(imp, mom) / abs(imp[0]), 1e-12, 0, "at_most")
    if tag == "explicit":
        with open(os.path.join(out, "scene.toml"), "rb") as f:
            sc = tomllib.load(f)
        fl = sc["fluid"]
        G, nu, h = fl["pressure_gradient"], fl["nu"], fl["length"][1]
        mu = fl["rho"] * nu
        window, t_end = sc["coupling"]["window"], sc["run"]["end_time"]
        rows = interface_csv.read(out)
        ref = 0.0
        nwin = round(t_end / window)
        for k in range(1, nwin + 1):
            t = k * window
            ref += window * sum((G * q["x"] * q["nx"] + mu * du_dy(q["y"], t, G, mu, nu, h) * q["ny"]) * q["area"]
                                for q in rows)
        rep.value("impulse_x_analytic", ref)
        rep.check("impulse_x_vs_analytic", imp[0], ref, 0.01, "rel")
rep.finish()
