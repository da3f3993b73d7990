#!/usr/bin/env python3
"""Momentum balance through the coupler (configs/verification/coupled_channel_momentum.toml): a
steady pressure-driven channel flow (walls y = 0, h; x and z periodic) past an fsi-rigid sphere.

The box's x-momentum in steady state: the driving force, pressure drop times cross-section
G L_x · L_y L_z, is taken up by the body and by the walls, so the reference for the body's force is
    F_ref = G L_x L_y L_z − F_walls,   F_walls = Σ_walls Σ_cells μ u_1/(Δ/2) Δ²
with u_1 the streamwise velocity of the wall-adjacent cells in the fluid's final field (the
solver's own wall flux: no-slip ghost u_0 = −u_1, so ∂u/∂y = 2u_1/Δ at the wall). Independent of
the immersed boundary, which only enters through the flow it leaves.

Checks, at D/Δ = 8 (the scene) and 16 (grid and marker spacing refined by 2):
 - the IBM force on the body (fluid.ibm_force_x) equals F_ref within 2%;
 - the run reached steady state: the IBM force changed by < 0.1% over the last 10% of the run;
 - the body takes a sizeable share of the drive (F_ref above 20% of G V), so the balance is not a
   small difference of two large numbers checked to a loose tolerance;
 - the forcing holds the body: rms marker slip below 1% of the sphere-free bulk velocity;
 - the force fsi-rigid received (the normal-probe tractions integrated over its markers) against
   F_ref: its error at least halves from D/Δ = 8 to 16 and is within 6% at 16 (measured 0.835 and
   0.958 of F_ref: the probe, unlike the IBM force, reconstructs the wall stress from the flow
   and needs resolution; its own check is in tests/verification/fluid_ibm);
 - without the sphere (the same channel run by fsi-fluid alone) the wall shear alone balances the
   drive within 0.5% (the harness's wall-shear integral is right).
Reported: F_ref, the body's share of the drive, Re, the probe over the IBM force, wall times."""
import csv
import glob
import os
import sys
import tomllib

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("coupled_channel_momentum", os.path.join(a.work, "metrics.json"))
scene = r.scene("configs/verification/coupled_channel_momentum.toml")
with open(scene, "rb") as f:
    sc = tomllib.load(f)
fl = sc["fluid"]
L = fl["length"]
mu = fl["rho"] * fl["nu"]
G = fl["pressure_gradient"]
drive = G * L[0] * L[1] * L[2]  # N: pressure drop G L_x times cross-section L_y L_z
u_b0 = G * L[1] ** 2 / (12 * mu)  # bulk velocity of the plain channel
radius = sc["solid"]["shape"][0]["radius"]
rep.value("drive_n", drive)


def wall_force(out, n):
    """μ ∂u/∂y integrated over both walls (N, along +x: the walls' resistance) from the final
    field of a run on n cells."""
    h = L[1] / n[1]  # Δ
    files = sorted(glob.glob(os.path.join(out, "**", "fields", "fluid_*.h5"), recursive=True))
    if not files:
        return float("nan")
    with h5py.File(files[-1], "r") as f:
        u = np.array(f["u"])  # cell-centred (mean of the two x-faces: same x-sum, x is periodic)
    if u.shape != (n[2], n[1], n[0]):
        raise SystemExit(f"channel_momentum: u has shape {u.shape}, expected (nz, ny, nx) = {n[::-1]}")
    u1 = u[:, 0, :].sum() + u[:, -1, :].sum()  # wall-adjacent cells of both walls
    return float(mu * 2.0 * u1 / h * h * h)


def run(name, text, sets=()):
    path = os.path.join(a.work, f"{name}.toml")
    with open(path, "w") as f:
        f.write(text)
    rc, out_text, m, out, secs = r.run(path, name, sets=sets, timeout=600)
    if rc != 0:
        print(out_text[-4000:])
    rep.check(f"{name}_exit_code", rc, 0, 0, "equal")
    rep.value(f"{name}_wall_s", secs)
    return (m or {}).get("values", {}), out


def balance(name, refine):
    """The sphere run at D/Δ = 8·refine; returns |1 − (force fsi-rigid received)/F_ref|."""
    n = [c * refine for c in fl["grid"]]
    sets = [] if refine == 1 else [f"fluid.grid=[{n[0]},{n[1]},{n[2]}]",
                                   f"solid.spacing={sc['solid']['spacing'] / refine}"]
    v, out = run(name, text, sets)
    f_walls = wall_force(out, n)
    f_ref = drive - f_walls
    f_ibm = v.get("fluid.ibm_force_x", float("nan"))
    rows = list(csv.DictReader(open(os.path.join(out, "history.csv")))) if os.path.exists(
        os.path.join(out, "history.csv")) else []
    rep.value(f"{name}_d_over_delta", 2 * radius * n[1] / L[1])
    rep.value(f"{name}_wall_shear_force_n", f_walls)
    rep.value(f"{name}_reference_body_force_n", f_ref)
    rep.value(f"{name}_ibm_force_n", f_ibm)
    rep.value(f"{name}_body_share_of_drive", f_ref / drive)
    rep.value(f"{name}_markers", v.get("fluid.markers", float("nan")))
    u_b = v.get("fluid.flow_rate", float("nan")) / (L[1] * L[2])
    rep.value(f"{name}_bulk_velocity", u_b)
    rep.value(f"{name}_reynolds", u_b * 2 * radius / fl["nu"])
    rep.check(f"{name}_ibm_force_vs_pressure_drop_minus_wall_shear", f_ibm, f_ref, 0.02, "rel")
    rep.check(f"{name}_body_share_of_drive_sizeable", f_ref / drive, 0.2, 0, "at_least")
    t1 = np.array([float(x["t1"]) for x in rows]) if rows else np.array([0.0])
    fx = np.array([float(x["fluid.ibm_force_x"]) for x in rows]) if rows else np.array([float("nan")])
    late = fx[t1 >= 0.9 * t1[-1]]
    rep.check(f"{name}_steady_ibm_force_change_last_10pct", float(np.ptp(late) / abs(fx[-1])), 1e-3, 0, "at_most")
    rep.check(f"{name}_slip_rms_over_bulk_velocity", v.get("fluid.slip_rms", float("nan")) / u_b0, 0.01, 0,
              "at_most")
    # what fsi-rigid received: the normal-probe tractions integrated over its markers
    f_rigid = v.get("solid.force_x", float("nan"))
    rep.value(f"{name}_rigid_force_n", f_rigid)
    rep.value(f"{name}_rigid_force_over_reference", f_rigid / f_ref)
    rep.value(f"{name}_probe_force_over_ibm", v.get("fluid.probe_force_x", float("nan")) / f_ibm)
    return abs(1.0 - f_rigid / f_ref)


text = open(scene).read()
err8 = balance("sphere", 1)
err16 = balance("sphere_d16", 2)
# the probe's error at least halves from D/Δ = 8 to 16 (measured 16.5% → 4.2%)
rep.check("rigid_force_error_halves_d8_to_d16", err16, 0.5 * err8, 0, "at_most")
rep.check("rigid_force_vs_balance_d16", err16, 0.06, 0, "at_most")

# The same channel without the body, fsi-fluid alone ([run], [fluid], [fluid.bc] of the scene):
# the walls alone take the drive, which checks the wall-shear integral above.
sections, keep = [], False
for line in text.splitlines():
    if line.startswith("["):
        keep = line.strip() in ("[run]", "[fluid]", "[fluid.bc]")
    if keep:
        sections.append(line)
_, pout = run("plain", "\n".join(sections).replace('name = "coupled_channel_momentum"',
                                                    'name = "channel_momentum_plain"') + "\n")
plain_walls = wall_force(pout, fl["grid"])
rep.value("plain_wall_shear_force_n", plain_walls)
rep.check("plain_wall_shear_vs_drive", plain_walls, drive, 0.005, "rel")
rep.finish()
