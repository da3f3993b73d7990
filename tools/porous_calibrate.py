#!/usr/bin/python3
"""G0 calibration on a finished run (DESIGN.md §4; the in-run version is the solid's phase setting
calibrate_exceedance, solid/calibration.hpp).

usage: porous_calibrate.py OUT [--snapshot FILE] [--exceedance 0.001 0.003] [--json FILE]

From a particle snapshot of the deformed, unbroken equilibrium (default: OUT/<solid>/
particles_000000.h5, which the solid writes at the calibration, i.e. the end of the elastic
phase) it rebuilds the bonds — reference positions = position − displacement on the lattice of
spacing Δ_s, every lattice offset n with 0 < |n| ≤ m (m + ½ with partial_volume) — takes the
stretch s = |x_j − x_i|/|n Δ_s| − 1 of every directed bond, s0 at each exceedance probability p
(at most ⌊pN⌋ bonds stretch more) and G0 = 6Eδ s0²/5 (3D). What it needs: the snapshot's
particles/position and particles/displacement, and solid.spacing, horizon_factor,
youngs_modulus, dimension, partial_volume from OUT/scene.toml. It cannot see which bonds broke or
which are no-fail, so it refuses a snapshot with damage > 0 and counts no-fail bonds (the in-run
calibration leaves them out).
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import porous_common as pc  # noqa: E402


def stencil(m, dimension, partial_volume):
    r = m + (0.5 if partial_volume else 0.0)
    n = int(np.ceil(r))
    rng = range(-n, n + 1)
    out = []
    for k in (rng if dimension == 3 else [0]):
        for j in rng:
            for i in rng:
                d2 = i * i + j * j + k * k
                if 0 < d2 and np.sqrt(d2) <= r * (1 + 1e-9):
                    out.append((i, j, k))
    return np.array(out, dtype=int)


def bond_stretches(position, displacement, spacing, m, dimension=3, partial_volume=False):
    """Stretches of every directed bond of the particles (reference = position − displacement)."""
    ref = position - displacement
    idx = np.rint((ref - ref.min(axis=0)) / spacing).astype(np.int64)
    if np.max(np.abs(ref - ref.min(axis=0) - idx * spacing)) > 1e-6 * spacing:
        raise ValueError("reference positions are not on a lattice of spacing %g" % spacing)
    shape = idx.max(axis=0) + 1
    grid = -np.ones(tuple(shape), dtype=np.int64)
    grid[idx[:, 0], idx[:, 1], idx[:, 2]] = np.arange(len(idx))
    out = []
    for off in stencil(m, dimension, partial_volume):
        t = idx + off
        ok = np.all((t >= 0) & (t < shape), axis=1)
        i = np.nonzero(ok)[0]
        j = grid[t[ok, 0], t[ok, 1], t[ok, 2]]
        has = j >= 0
        i, j = i[has], j[has]
        length = np.sqrt(float(off @ off)) * spacing
        out.append(np.linalg.norm(position[j] - position[i], axis=1) / length - 1.0)
    return np.concatenate(out) if out else np.zeros(0)


def fracture_energy(s0, youngs_modulus, horizon, dimension=3, plane_strain=False):
    if dimension == 3:
        return 6.0 * youngs_modulus * horizon * s0**2 / 5.0
    if plane_strain:
        return 12.0 * youngs_modulus * horizon * s0**2 / (5.0 * np.pi)
    return 9.0 * youngs_modulus * horizon * s0**2 / (4.0 * np.pi)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--snapshot")
    ap.add_argument("--exceedance", type=float, nargs="+", default=[0.001, 0.003])
    ap.add_argument("--json", help="write the result here (default OUT/calibration_tool.json)")
    a = ap.parse_args(argv)
    scene = pc.load_scene(a.out)
    sol = scene.get("solid", {})
    spacing = float(sol.get("spacing", 1.5625e-3))
    m = float(sol.get("horizon_factor", 3.0))
    dim = int(sol.get("dimension", 3))
    e_mod = float(sol.get("youngs_modulus", 1e9))
    snap = a.snapshot
    if not snap:
        sdir = pc.participant_dir(a.out, scene, "fsi-solid") or a.out
        snaps = pc.particle_snapshots(sdir)
        if not snaps:
            sys.exit(f"porous_calibrate: no particles_*.h5 in {sdir}")
        snap = snaps[0]
    p = pc.read_particles(snap, ("position", "displacement", "damage"))
    if "displacement" not in p:
        sys.exit(f"porous_calibrate: {snap} has no particles/displacement")
    if "damage" in p and np.any(p["damage"] > 0):
        sys.exit(f"porous_calibrate: {snap} has damaged particles: calibrate on an unbroken state")
    s = bond_stretches(p["position"], p["displacement"], spacing, m, dim, bool(sol.get("partial_volume", False)))
    horizon = m * spacing
    res = {"snapshot": os.path.abspath(snap), "time": p["time"], "bonds": int(s.size), "cases": []}
    for pe in a.exceedance:
        s0 = pc.exceedance_quantile(s, pe)
        g0 = fracture_energy(s0, e_mod, horizon, dim, sol.get("plane", "stress") == "strain")
        res["cases"].append({"exceedance": pe, "critical_stretch": s0, "fracture_energy": g0})
        print(f"p = {pe:g}: s0 = {s0:.6g}, G0 = {g0:.6g} J/m^2 ({s.size} directed bonds)")
    path = a.json or os.path.join(a.out, "calibration_tool.json")
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(res, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
