"""Shared readers and formulas of the porous-channel post-processing (tools/porous_*.py).

A coupled run directory OUT holds scene.toml (the resolved scene), history.csv (the coupler's
windows) and one folder per participant; the porous scene's per-window results are in
OUT/<fluid>/window_metrics.csv (channel_flow_rate, channel_p_upstream, channel_p_downstream,
channel_pressure_drop, permeability, permeability_d2) and OUT/<solid>/window_metrics.csv
(porosity, particles_in_box, mean_damage, broken_bonds, medium_force_x/y/z, critical_stretch),
first column t (s, window end). An implicit window writes one row per iteration: the last row
of a given t is the accepted one (read_window_metrics keeps it).
"""
import csv
import glob
import os
import tomllib

import numpy as np


def read_csv_columns(path):
    """Columns of a numeric CSV as {name: np.array}."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty file")
    header, body = rows[0], [r for r in rows[1:] if r]
    data = np.array([[float(v) for v in r] for r in body], dtype=float).reshape(len(body), len(header))
    return {name: data[:, i] for i, name in enumerate(header)}


def read_window_metrics(path):
    """window_metrics.csv with repeated t (implicit iterations, a restart) reduced to the last row
    per t, sorted by t."""
    cols = read_csv_columns(path)
    t = cols["t"]
    keep = {}
    for i, ti in enumerate(t):
        keep[ti] = i  # the last row wins
    idx = np.array([keep[ti] for ti in sorted(keep)], dtype=int)
    return {k: v[idx] for k, v in cols.items()}


def load_scene(run_dir):
    with open(os.path.join(run_dir, "scene.toml"), "rb") as f:
        return tomllib.load(f)


def participant_dir(run_dir, scene, program):
    """OUT/<name> of the first participant running `program` (fsi-fluid / fsi-solid)."""
    for p in scene.get("participant", []):
        if p.get("program") == program:
            return os.path.join(run_dir, p["name"])
    return None


def scales(scene):
    """(U_b m/s, h m, ρ_f kg/m³, D m, t0 = h/U_b s) from the resolved scene. U_b = fluid.bulk_velocity,
    else fluid.velocity_scale, else 1 m/s (a pressure-driven scene without either; the summary
    records the value used)."""
    fl = scene.get("fluid", {})
    u_b = float(fl.get("bulk_velocity", 0.0)) or float(fl.get("velocity_scale", 0.0)) or 1.0
    h = float(fl.get("length", [1.0, 1.0, 1.0])[1])
    rho = float(fl.get("rho", 1000.0))
    d = float(fl.get("channel", {}).get("grain_diameter", 0.0))
    if d == 0.0:
        for s in scene.get("solid", {}).get("shape", []):
            if s.get("kind") == "porous":
                d = float(s.get("diameter", 0.0))
                break
    return u_b, h, rho, d, h / u_b


def kozeny_carman(diameter, porosity):
    """Kozeny–Carman permeability of a bed of spheres: k = D² φ³ / (180 (1 − φ)²) (m²)."""
    phi = np.asarray(porosity, dtype=float)
    return diameter**2 * phi**3 / (180.0 * (1.0 - phi) ** 2)


def cdf_level(values, level):
    """σ at which the empirical CDF reaches `level`: the ⌈level N⌉-th smallest value (1-based)."""
    v = np.sort(np.asarray(values, dtype=float))
    if v.size == 0:
        raise ValueError("cdf_level: empty sample")
    k = int(np.ceil(level * v.size)) - 1
    return float(v[min(max(k, 0), v.size - 1)])


def exceedance_quantile(values, p):
    """The (N − ⌊pN⌋)-th smallest value: at most ⌊pN⌋ values exceed it (solid/calibration.hpp)."""
    v = np.sort(np.asarray(values, dtype=float))
    if v.size == 0:
        raise ValueError("exceedance_quantile: empty sample")
    k = int(np.floor(p * v.size))
    return float(v[v.size - 1 - k])


def particle_snapshots(solid_dir):
    return sorted(glob.glob(os.path.join(solid_dir, "particles_*.h5")))


def read_particles(path, fields=("position", "displacement", "damage", "max_principal_stress")):
    import h5py

    with h5py.File(path, "r") as f:
        out = {k: np.array(f["particles/" + k]) for k in fields if "particles/" + k in f}
        if "particles/removed" in f:  # eroded material (solid.particles_removed) is not the medium
            alive = np.array(f["particles/removed"]) == 0
            out = {k: v[alive] for k, v in out.items()}
        out["time"] = float(f.attrs["time"]) if "time" in f.attrs else float("nan")
    return out


def fluid_snapshots(fluid_dir):
    return sorted(glob.glob(os.path.join(fluid_dir, "fields", "fluid_*.h5")))


def read_fluid(path):
    """Cell-centred u, v, w, p as arrays indexed [z, y, x], and the time."""
    import h5py

    with h5py.File(path, "r") as f:
        out = {k: np.array(f[k]) for k in ("u", "v", "w", "p") if k in f}
        out["time"] = float(f.attrs["time"]) if "time" in f.attrs else float("nan")
    return out
