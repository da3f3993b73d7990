#!/usr/bin/env python3
"""Run-time estimate of a coupled fluid–solid scene, printed by ./fsi run before it launches, and
its check against a run's measured windows.

    python3 tools/fsi_estimate.py SCENE.toml          # the estimate (a scene or a resolved one)
    python3 tools/fsi_estimate.py --check RUN_DIR     # measured s/window per phase vs the estimate

Cost model (per window, serial-explicit: the participants' costs add up):
    fluid  = fluid steps × (cells × c_cell[diffusion] + markers × c_marker)
    solid  = substeps × particles × bonds per particle × c_bond[breaking] + particles × c_particle
             (a frozen phase: no substeps, only the per-window diagnostics)
    other  = c_window + markers × c_exchange (coupler, the exchange)
with substeps = ceil(window / (dt_safety × dt_limit)), dt_limit = C_DT × Δ_s √(ρ_s/E) (the
PMB lattice at m = δ/Δ_s = 3; 2/ω_max of the bond operator scales so), particles = the solid
fraction of each shape / Δ_s³ (a porous shape: 1 - φ of its box), markers = its surface / Δ_s²
(the Boolean-model surface of overlapping spheres, φ·(-ln φ)·6/D per volume, plus the block's
faces, times the measured fraction of it that carries markers), bonds per particle = the lattice
points within m (122 at m = 3). A quasi-static solid: QS_APPLICATIONS operator applications per
window in place of the substeps (DESIGN.md §3; not measured here).
Grids below ~3e4 cells run cheaper per cell (the fluid's arrays in cache: 0.37× at 32 × 16 × 16),
so the model over-estimates them up to ~3×. The per-unit costs were measured on this machine (bench/RESULTS.md, "Run-time estimate") while 4
agents shared it; the estimate scales them with the load average now (see LOAD_SHARE_REF, SHARE_EXPONENT).
"""
import argparse
import math
import os
import sys


# Per-unit costs, wall seconds, measured 2026-12-21 on this machine at load 8-10 (4 agents on 2
# cores; bench/RESULTS.md, "Run-time estimate"): the demo (64 x 32 x 32) and the seed scene
# (128 x 64 x 64, phi = 0.65), the demo with explicit diffusion, history.csv medians per phase;
# the marker cost is bench/RESULTS.md's fsi_ibm_ns_per_marker_substep (2.3 us at load 10): the
# porous runs have markers/cells fixed by the medium, so they cannot separate it from the cells.
C_CELL = {"implicit": 1.68e-6, "explicit": 2.4e-7}   # s per cell per fluid step, IBM markers apart
C_MARKER = 2.3e-6                                    # s per IBM marker per fluid step (bench fsi, loaded)
C_BOND = {False: 5.5e-9, True: 7.3e-9}               # s per directed bond per solid substep (breaking?)
C_PARTICLE = 5.0e-7                                  # s per particle per window (diagnostics, even frozen)
C_WINDOW = 3.4e-3                                    # s per window: coupler, exchange set-up
C_EXCHANGE = 7.3e-7                                  # s per marker per window: the exchange
C_DT = 0.993                                         # the solid's dt / (dt_safety Δ_s √(ρ_s/E)), contact on
MARKER_FRACTION = 0.63                               # markers / (surface / Δ_s²), measured 0.61 and 0.65
QS_APPLICATIONS = 100                                # operator applications per quasi-static window
# The machine's load: a run's processes get about cores / (load + 1) of a core each, so wall costs
# grow with share = max(1, (load + 1) / cores). The costs above were measured at share ≈ 4.5
# (load 8-10 on 2 cores); an estimate is scaled by (share_now / LOAD_SHARE_REF)^SHARE_EXPONENT.
# The exponent is measured, not 1: the idle machine (2026-12-23, share 1, the estimate test's demo
# cut, 5 repeats) ran it 1.52-1.76x slower than cost / 4.5, i.e. share 4.5 cost only ~2.7x idle
# (other jobs sleep, ours wait on each other); (1 / 4.5)^(2/3) = 0.367 = 1.65 / 4.5.
LOAD_SHARE_REF = 4.5
SHARE_EXPONENT = 2.0 / 3.0
# Ranks: a program's per-step work runs min(ranks, cores)^RANK_POWER times faster (the other programs
# wait asleep meanwhile). Measured idle 2026-12-23 on the seed scene (phi = 0.65, 2 windows per
# phase), 1 -> 2 ranks: the solid's substeps 1.89x (elastic) and 1.88x (fracture), the fluid's
# rigid-phase step 1.52x. The per-particle diagnostics of a frozen solid do not speed up.
RANK_POWER = {"fluid": 0.60, "solid": 0.91}


def rank_speedup(ranks, program):
    """How much faster a program's per-step work runs on `ranks` ranks than on one."""
    return max(1, min(int(ranks), os.cpu_count() or 1)) ** RANK_POWER[program]


def load_share(load=None):
    """max(1, (load + 1) / cores) for the given load average (default: the last minute's)."""
    if load is None:
        load = os.getloadavg()[0]
    return max(1.0, (float(load) + 1.0) / (os.cpu_count() or 1))


def lattice_neighbours(m):
    r = int(math.floor(m + 1e-9))
    return sum(1 for i in range(-r, r + 1) for j in range(-r, r + 1) for k in range(-r, r + 1)
               if (i or j or k) and i * i + j * j + k * k <= m * m * (1 + 1e-9))


def _box(s):
    lo, hi = [float(v) for v in s.get("min", [0, 0, 0])], [float(v) for v in s.get("max", [0, 0, 0])]
    return [max(0.0, b - a) for a, b in zip(lo, hi)]


def solid_counts(sec):
    """(particles, markers) of the solid section's shapes (estimates, see the module doc)."""
    h = float(sec.get("spacing", 1.5625e-3))
    particles = markers = 0.0
    for s in sec.get("shape", []):
        if s.get("op", "add") != "add":
            continue
        kind = s.get("kind", "box")
        if kind in ("box", "porous"):
            e = _box(s)
            vol = e[0] * e[1] * e[2]
            faces = 2 * (e[0] * e[1] + e[1] * e[2] + e[0] * e[2])
            if kind == "porous":
                phi = float(s.get("porosity", 0.5))
                d = float(s.get("diameter", 0.01))
                solid = 1.0 - phi
                if s.get("mode", "solid-spheres").startswith("void"):
                    phi, solid = 1.0 - phi, phi  # the same Boolean surface with the roles swapped
                surface = vol * phi * -math.log(max(phi, 1e-9)) * 6.0 / d + solid * faces
                particles += solid * vol / h ** 3
                markers += MARKER_FRACTION * surface / h ** 2
            else:
                particles += vol / h ** 3
        elif kind == "sphere":
            r = float(s.get("radius", 0.0))
            particles += 4.0 / 3.0 * math.pi * r ** 3 / h ** 3
            markers += MARKER_FRACTION * 4.0 * math.pi * r ** 2 / h ** 2
        else:  # cylinder
            r = float(s.get("radius", 0.0))
            ln = math.dist([float(x) for x in s.get("p0", [0, 0, 0])], [float(x) for x in s.get("p1", [0, 0, 1])])
            particles += math.pi * r * r * ln / h ** 3
            markers += MARKER_FRACTION * 2.0 * math.pi * r * ln / h ** 2
    return particles, markers


def _participants(scene):
    fluid = next((p for p in scene.get("participant", []) if p.get("program", "").endswith("fsi-fluid")), None)
    solid = next((p for p in scene.get("participant", []) if p.get("program", "").endswith("fsi-solid")), None)
    return fluid, solid


def phases(scene, solid_name):
    """[(name, t_start, t_end, frozen, breaking)] from [[schedule]] (one phase without it)."""
    sec = scene.get(solid_name, {}) if solid_name else {}
    state = {"frozen": bool(sec.get("frozen", False)), "breaking": bool(sec.get("breaking", True))}
    t_end = float(scene.get("run", {}).get("end_time", 0.0))
    sched = sorted(scene.get("schedule", []) or [{"start": 0.0, "name": "run", "settings": []}],
                   key=lambda s: float(s.get("start", 0.0)))
    out = []
    for i, s in enumerate(sched):
        for kv in s.get("settings", []):
            key, _, val = kv.partition("=")
            who, _, k = key.partition(".")
            if who == solid_name and k in state:
                state[k] = val.strip().lower() == "true"
        t1 = float(sched[i + 1]["start"]) if i + 1 < len(sched) else t_end
        out.append((s.get("name", f"phase{i}"), float(s.get("start", 0.0)), min(t1, t_end),
                    state["frozen"], state["breaking"]))
    return [p for p in out if p[2] > p[1]]


def fluid_steps(fl, window):
    """Fluid steps per window: window / fluid.dt, or with fluid.dt = 0 (adaptive, the default)
    and explicit diffusion the viscous limit's, fluid.cfl × 1.65/12 Δ²/ν (fluid/src/timestep.cpp;
    the convective limit binds only above ~1 m/s at these grids); adaptive implicit: one step."""
    fdt = float(fl.get("dt", 0.0))  # fluid.dt defaults to 0: adaptive (fluid_schema.cpp)
    if fdt <= 0.0 and fl.get("diffusion", "explicit") == "explicit" and float(fl.get("nu", 0.0)) > 0.0:
        spacing = float(fl.get("length", [1.0])[0]) / int(fl.get("grid", [1])[0])
        fdt = float(fl.get("cfl", 0.9)) * 1.65 / 12.0 * spacing * spacing / float(fl["nu"])
    return max(1, math.ceil(window / fdt - 1e-9)) if fdt > 0.0 else 1


def estimate(scene, load=None):
    """{'windows', 'fluid_s', 'solid_s', 'other_s', 'total_s', 'phases': [{name, windows, s_per_window,
    fluid_s_per_window, solid_s_per_window, substeps}], 'particles', 'markers'} of a coupled scene."""
    fluid_p, solid_p = _participants(scene)
    share = load_share(load)
    scale = (share / LOAD_SHARE_REF) ** SHARE_EXPONENT
    window = float(scene.get("coupling", {}).get("window", 0.0))
    if window <= 0.0:
        raise ValueError("coupling.window is not a fixed positive window")
    fl = scene.get(fluid_p["name"], {}) if fluid_p else {}
    so = scene.get(solid_p["name"], {}) if solid_p else {}
    cells = math.prod(int(g) for g in fl.get("grid", [0, 0, 0])) if fluid_p else 0
    fsteps = fluid_steps(fl, window)
    particles, markers = solid_counts(so) if solid_p else (0.0, 0.0)
    fluid_speedup = rank_speedup(fluid_p.get("ranks", 1), "fluid") if fluid_p else 1.0
    solid_speedup = rank_speedup(solid_p.get("ranks", 1), "solid") if solid_p else 1.0
    per_fluid = scale / fluid_speedup * fsteps * (cells * C_CELL.get(fl.get("diffusion", "explicit"), C_CELL["explicit"])
                                                  + markers * C_MARKER)
    bonds = lattice_neighbours(float(so.get("horizon_factor", 3.0)))
    h = float(so.get("spacing", 1.5625e-3))
    e, rho = float(so.get("youngs_modulus", 1e9)), float(so.get("density", 2500.0))
    qs = so.get("dynamics", "dynamic") == "quasi-static"
    if qs:
        substeps = QS_APPLICATIONS
    else:
        dt = float(so.get("dt", 0.0)) or float(so.get("dt_safety", 0.8)) * C_DT * h * math.sqrt(rho / e)
        substeps = math.ceil(window / dt - 1e-9)
    res = {"steady_ends": [str(e.get("name", "")) for e in scene.get("schedule", []) if e.get("steady_metric")],
           "load_share": share, "windows": 0, "fluid_s": 0.0, "solid_s": 0.0, "other_s": 0.0, "phases": [], "particles": particles,
           "markers": markers, "bonds_per_particle": bonds}
    for name, t0, t1, frozen, breaking in phases(scene, solid_p["name"] if solid_p else None):
        n = math.ceil((t1 - t0) / window - 1e-9)
        ss = 0 if frozen or not solid_p else substeps
        per_solid = scale * (ss * particles * bonds * C_BOND[bool(breaking)] / solid_speedup + particles * C_PARTICLE)
        other = scale * (C_WINDOW + markers * C_EXCHANGE)
        res["phases"].append({"name": name, "windows": n, "substeps": ss, "fluid_s_per_window": per_fluid,
                              "solid_s_per_window": per_solid, "s_per_window": per_fluid + per_solid + other})
        res["windows"] += n
        res["fluid_s"] += n * per_fluid
        res["solid_s"] += n * per_solid
        res["other_s"] += n * other
    res["total_s"] = res["fluid_s"] + res["solid_s"] + res["other_s"]
    return res


def duration(s):
    if s >= 3600:
        return f"{s / 3600:.3g} h"
    if s >= 60:
        return f"{s / 60:.3g} min"
    return f"{s:.3g} s"


def line(est):
    steady = est.get("steady_ends")  # a steady phase end shortens the run
    bound = "at most " if steady else ""
    ends = f"; phase {', '.join(steady)} ends earlier once steady ([[schedule]] steady_metric)" if steady else ""
    return (f"estimate: {bound}{est['windows']} windows, ~{duration(est['total_s'])}{ends} (fluid {duration(est['fluid_s'])}, "
            f"solid {duration(est['solid_s'])}; at {est['load_share']:.2g} runnable per core (load); "
            f"~{est['particles']:.3g} particles, ~{est['markers']:.3g} markers; "
            f"per window " + ", ".join(f"{p['name']} {p['s_per_window']:.3g} s" for p in est["phases"])
            + "; tools/fsi_estimate.py --check RUN_DIR compares with the run)")


def announce(scene):
    """The one-line estimate ./fsi run prints before a coupled run (never stops the run)."""
    try:
        print(line(estimate(scene)), flush=True)
    except (ValueError, KeyError, TypeError, ZeroDivisionError) as e:
        print(f"estimate: not available ({e})", flush=True)


def check(run_dir, load=None):
    """[(phase, windows measured, measured s/window, estimated s/window, ratio)] from RUN_DIR/history.csv
    (a running run's first windows do), the estimate at `load` (default: the last minute's, i.e.
    the run's own for a run just finished); measured = the mean wall_s over the phase's windows, the
    run's first window left out (one-time set-up: FFTW plans, the first exchange)."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import porous_common as pc  # numpy: only for --check, not on ./fsi run's path
    scene = pc.load_scene(run_dir)
    est = estimate(scene, load)
    h = pc.read_csv_columns(os.path.join(run_dir, "history.csv"))
    rows = []
    for i, p in enumerate(est["phases"]):
        sel = (h["phase"] == i) & (h["window"] > 0)
        n = int(sel.sum())
        if n == 0:
            continue
        meas = float(h["wall_s"][sel].sum()) / n
        rows.append((p["name"], n, meas, p["s_per_window"], meas / p["s_per_window"]))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description="run-time estimate of a coupled scene")
    ap.add_argument("path", help="a scene (.toml), or a run directory with --check")
    ap.add_argument("--check", action="store_true", help="compare RUN_DIR's measured windows with the estimate")
    ap.add_argument("--load", type=float, help="the machine's load average to estimate at (default: now)")
    a = ap.parse_args(argv)
    if a.check:
        rows = check(a.path, a.load)
        if not rows:
            print(f"fsi_estimate: no windows in {a.path}/history.csv", file=sys.stderr)
            return 1
        for name, n, meas, est, ratio in rows:
            print(f"{name}: {n} windows, measured {meas:.4g} s/window, estimated {est:.4g} s/window "
                  f"(measured/estimated {ratio:.2f})")
        return 0
    import tomllib
    with open(a.path, "rb") as f:
        print(line(estimate(tomllib.load(f), a.load)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
