#!/usr/bin/env python3
"""fsi-fluid + fsi-solid through the coupler: a fixed cube in steady plane Poiseuille flow at
constant pressure gradient (configs/verification/coupled_poiseuille_block.toml).

Checks, with the analytic traction t = −p n + μ(∇u+∇uᵀ)n of u = G/(2μ) y(h−y) e_x, p = −G x:
 (a) the tractions the solid received at its markers (OUT/solid/interface_r*.csv) equal the
     analytic ones to discretisation accuracy: max |t − t_ref| / max |t_ref| ≤ 2e-3 (the run starts
     from the parabola without the discrete steady state's offset GΔ²/(8μ), whose decay disturbs
     the wall gradients by O(Δ²/h²) ≈ 4e-3 of G h/μ at most; p and u' are linear, so the
     interpolation itself is exact);
 (b) the total force the solid applied, Σ t A, equals the analytic surface integral (0: pressure
     force +G V and shear force −G V cancel) within 5e-3 G V (the same offset decay, see the scene),
     the marker sum of the analytic traction is 0 as well (the markers close the surface), and the
     force the fluid computed equals the solid's; both errors fall as Δ² (observed order ≥ 1.8
     from 16 to 32 cells across the channel);
 (c) MPMD and separate launches give identical results (every traction bit, the force metrics);
 (d) serial-explicit and serial-implicit both run; implicit converges (2 iterations per window with
     min_iterations = 2, so every window restores the saved states) and gives the same tractions
     to round-off (one-way coupling, fixed solid).
"""
import csv
import glob
import math
import os
import sys
import tomllib

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_poiseuille_block", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/coupled_poiseuille_block.toml")


def interface(out):
    rows = []
    for path in sorted(glob.glob(os.path.join(out, "solid", "interface_r*.csv"))):
        with open(path) as f:
            rows += [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    return sorted(rows, key=lambda row: row["id"])


def traction_error(rows):
    err = tmax = 0.0
    for row in rows:
        ref = t_ref(row)
        err = max(err, math.dist((row["tx"], row["ty"], row["tz"]), ref))
        tmax = max(tmax, math.hypot(*ref))
    return err / tmax if rows else float("nan")


def run(name, sets=(), launch=None):
    rc, text, m, out, secs = r.run(scene, name, sets, launch=launch)
    if rc != 0:
        print(text[-4000:])
    rep.check(f"{name}_exit_code", rc, 0, 0, "equal")
    rep.value(f"{name}_wall_s", secs)
    return (m or {}).get("values", {}), interface(out), out


values, rows, out = run("explicit_mpmd")
with open(os.path.join(out, "scene.toml"), "rb") as f:
    sc = tomllib.load(f)
G = sc["fluid"]["pressure_gradient"]
mu = sc["fluid"]["rho"] * sc["fluid"]["nu"]
h = sc["fluid"]["length"][1]
box = sc["solid"]["shape"][0]
volume = math.prod(hi - lo for lo, hi in zip(box["min"], box["max"]))


def t_ref(row):
    x, y, n = row["x"], row["y"], (row["nx"], row["ny"], row["nz"])
    du = G / (2 * mu) * (h - 2 * y)
    return (G * x * n[0] + mu * du * n[1], G * x * n[1] + mu * du * n[0], G * x * n[2])


# (a) tractions at the markers
err = tmax = 0.0
fref = [0.0, 0.0, 0.0]
for row in rows:
    ref = t_ref(row)
    got = (row["tx"], row["ty"], row["tz"])
    err = max(err, math.dist(got, ref))
    tmax = max(tmax, math.hypot(*ref))
    for c in range(3):
        fref[c] += ref[c] * row["area"]
n_expected = 6 ** 3 - 4 ** 3  # surface particles of the 6³ cube
rep.check("markers", len(rows), n_expected, 0, "equal")
rep.check("markers_loaded", values.get("solid.markers_loaded", -1), n_expected, 0, "equal")
rel = err / tmax if rows else float("nan")
rep.check("traction_error_max_rel", rel, 2e-3, 0, "at_most")
rep.value("traction_ref_max_pa", tmax)

# (b) total force: analytic integral over the closed surface is 0; scale G V
scale = G * volume
rep.value("force_scale_GV_n", scale)
for c, axis in enumerate("xyz"):
    rep.check(f"force_{axis}_vs_analytic", values.get(f"solid.force_{axis}", float("nan")), 0.0, 5e-3 * scale,
              "abs")
    rep.check(f"force_{axis}_analytic_marker_sum", fref[c], 0.0, 1e-12 * scale, "abs")
    rep.check(f"force_{axis}_fluid_equals_solid", values.get(f"fluid.force_{axis}", float("nan")),
              values.get(f"solid.force_{axis}", float("inf")), 1e-12 * scale, "abs")
rep.value("pressure_force_x_n", sum(G * row["x"] * row["nx"] * row["area"] for row in rows))

# refinement: 32 cells across (bulk velocity for an exact initial parabola on 32 cells)
v32, rows32, _ = run("explicit_mpmd_32", ["fluid.grid=[32, 32, 16]", "fluid.bulk_velocity=1.00048828125"])
rel32 = traction_error(rows32)
rep.value("traction_error_max_rel_32", rel32)
rep.check("traction_error_order", math.log2(rel / rel32), 1.8, 0, "at_least")
f16, f32 = abs(values.get("solid.force_x", float("nan"))), abs(v32.get("solid.force_x", float("nan")))
rep.value("force_x_32", f32)
rep.check("force_x_error_order", math.log2(f16 / f32), 1.8, 0, "at_least")

# (c) separate launch: identical
v_sep, rows_sep, _ = run("explicit_separate", launch="separate")
same = len(rows_sep) == len(rows) and all(
    p[k] == q[k] for p, q in zip(rows, rows_sep) for k in ("id", "tx", "ty", "tz"))
rep.check("separate_identical_tractions", int(same), 1, 0, "equal")
for key in ("solid.force_x", "solid.force_y", "fluid.kinetic_energy"):
    rep.check(f"separate_identical_{key}", v_sep.get(key, float("nan")), values.get(key, float("inf")), 0, "equal")

# (d) serial-implicit
# min_iterations = 2: every window is repeated once, so both programs restore their saved state
# (a missed restore trips their t0 check; an inexact one changes the tractions).
v_imp, rows_imp, _ = run("implicit_mpmd", ["coupling.scheme=\"serial-implicit\"", "coupling.convergence.min_iterations=2"])
windows = v_imp.get("coupler.windows", float("nan"))
iters = v_imp.get("coupler.iterations_total", float("nan"))
rep.value("implicit_windows", windows)
rep.value("implicit_iterations_total", iters)
rep.check("implicit_iterations_per_window", iters / windows if windows else float("nan"), 2.0, 0, "equal")
dev = max((math.dist((p["tx"], p["ty"], p["tz"]), (q["tx"], q["ty"], q["tz"])) for p, q in zip(rows, rows_imp)),
          default=float("nan"))
rep.check("implicit_markers", len(rows_imp), len(rows), 0, "equal")
rep.check("implicit_equals_explicit_traction", dev / tmax, 1e-12, 0, "at_most")
rep.finish()
