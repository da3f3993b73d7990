#!/usr/bin/python3
"""The porous post-processing tools on synthetic inputs with known answers:
- porous_plots.py: window_metrics.csv with repeated t (implicit iterations: the last row counts),
  a stress sample σ/(ρ_f U_b²) = a permutation of 1..1000 (σ_f at CDF 0.997 = 997, 0.999 = 999),
  the Kozeny–Carman k of φ = 0.6 and D = 0.01 m (7.5e-7 m²), the PNGs written;
- porous_calibrate.py: a lattice under x' = X + a X e_x + b Y e_x, whose bond stretches per
  lattice offset are known in closed form (count of pairs per offset = Π (N_d − |n_d|));
- porous_ensemble.py: a stand-in runner, 3 seeds at once (--jobs 2) and one failing seed:
  mean and standard deviation exact, the bracket overrides passed, the failure reported;
- steady_end.py: k(t) = 1 + e^{-t/τ} with τ = span, whose range over a span, e^{-t/τ}(e − 1),
  reaches tol (1 + e^{-t/τ}) at t = τ ln((e − 1 − tol)/tol): the first window edge past it.
usage: test_porous_tools.py --root SRC --work DIR
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("--root", required=True)
ap.add_argument("--work", required=True)
args = ap.parse_args()
TOOLS = os.path.join(args.root, "tools")
HERE = os.path.dirname(os.path.abspath(__file__))
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def near(a, b, rel=1e-12):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in (0, 1):
        print(p.stdout, p.stderr)
    return p


def write_h5(path, time, **datasets):
    with h5py.File(path, "w") as f:
        f.attrs["time"] = time
        for k, v in datasets.items():
            f[k] = v


# ---------------------------------------------------------------- porous_plots.py
out = os.path.join(args.work, "run")
for d in ("fluid/fields", "solid"):
    os.makedirs(os.path.join(out, d))
with open(os.path.join(out, "scene.toml"), "w") as f:
    f.write('[[participant]]\nname = "fluid"\nprogram = "fsi-fluid"\nranks = 1\n'
            '[[participant]]\nname = "solid"\nprogram = "fsi-solid"\nranks = 1\n'
            '[fluid]\nbulk_velocity = 0.1\nlength = [0.2, 0.1, 0.05]\nrho = 1000.0\n'
            '[fluid.channel]\ngrain_diameter = 0.01\n[solid]\nspacing = 0.01\n')
with open(os.path.join(out, "fluid", "window_metrics.csv"), "w") as f:
    f.write("t,max_divergence,permeability\n0,0,nan\n0.5,0,9.9\n0.5,0,2e-6\n1,0,3e-6\n1.5,0,4e-6\n1.5,0,99\n1.5,0,5e-6\n")
with open(os.path.join(out, "solid", "window_metrics.csv"), "w") as f:
    f.write("t,broken_bonds,porosity\n0.5,0,0.6\n1,5,0.61\n1.5,9,0.62\n")
rng = np.random.default_rng(3)
sigma_scale = 1000.0 * 0.1**2
n = 1000
pos = np.column_stack([rng.uniform(0, 0.2, n), rng.uniform(0, 0.1, n), np.full(n, 0.025)])
for i, (t, perm) in enumerate([(1.0, np.arange(1, n + 1)), (2.0, 2.0 * np.arange(1, n + 1))]):
    write_h5(os.path.join(out, "solid", f"particles_{i:06d}.h5"), t,
             **{"particles/max_principal_stress": rng.permutation(perm) * sigma_scale,
                "particles/position": pos, "particles/damage": rng.uniform(0, 1, n)})
shape = (5, 10, 20)
write_h5(os.path.join(out, "fluid", "fields", "fluid_0000000010.h5"), 2.0,
         u=np.full(shape, 0.3), v=np.full(shape, 0.4), w=np.zeros(shape), p=np.zeros(shape))
p = run(["/usr/bin/python3", os.path.join(TOOLS, "porous_plots.py"), out])
check(p.returncode == 0, "porous_plots.py exits 0: " + p.stderr.strip()[-300:])
summary = json.load(open(os.path.join(out, "porous_summary.json")))
for png in ("porosity_permeability.png", "stress_pdf.png", "midplane.png"):
    check(os.path.getsize(os.path.join(out, png)) > 1000, png + " written")
check(near(summary["t0"], 1.0), "t0 = h/U_b = 1 s")
check(summary["permeability_first"] == 2e-6 and summary["permeability_last"] == 5e-6,
      "window metrics: the last row of each repeated t is kept")
check(near(summary["kozeny_carman_first"], 1e-4 * 0.6**3 / (180 * 0.4**2)), "Kozeny–Carman k of φ = 0.6, D = 1 cm")
before, after = summary["stress"]["before fracture"], summary["stress"]["after"]
check(near(before["sigma_f_0.997"], 997.0) and near(before["sigma_f_0.999"], 999.0), "σ_f at CDF 0.997 / 0.999 (before)")
check(near(after["sigma_f_0.999"], 1998.0) and after["time"] == 2.0, "σ_f of the last snapshot (after)")

# ---------------------------------------------------------------- porous_calibrate.py
cal = os.path.join(args.work, "cal")
os.makedirs(os.path.join(cal, "solid"))
h, N, m, a_, b_, E = 1e-3, (8, 6, 5), 3.0, 2e-3, 1e-3, 1e9
with open(os.path.join(cal, "scene.toml"), "w") as f:
    f.write('[[participant]]\nname = "solid"\nprogram = "fsi-solid"\nranks = 1\n'
            f"[solid]\nspacing = {h!r}\nhorizon_factor = {m!r}\nyoungs_modulus = {E!r}\n")
I, J, K = np.meshgrid(*[np.arange(k) for k in N], indexing="ij")
ref = np.column_stack([(I.ravel() + 0.5) * h, (J.ravel() + 0.5) * h, (K.ravel() + 0.5) * h]) + [0.01, 0.0, -0.02]
cur = ref.copy()
cur[:, 0] = ref[:, 0] * (1 + a_) + b_ * ref[:, 1]
write_h5(os.path.join(cal, "solid", "particles_000000.h5"), 0.5,
         **{"particles/position": cur, "particles/displacement": cur - ref, "particles/damage": np.zeros(len(ref))})
expect = []
r = int(m)
for nx in range(-r, r + 1):
    for ny in range(-r, r + 1):
        for nz in range(-r, r + 1):
            L2 = nx * nx + ny * ny + nz * nz
            if L2 == 0 or L2 > m * m * (1 + 1e-9):
                continue
            count = max(0, N[0] - abs(nx)) * max(0, N[1] - abs(ny)) * max(0, N[2] - abs(nz))
            s = np.hypot(np.hypot(nx * (1 + a_) + b_ * ny, ny), nz) / np.sqrt(L2) - 1.0
            expect += [s] * count
expect = np.sort(expect)
p = run(["/usr/bin/python3", os.path.join(TOOLS, "porous_calibrate.py"), cal, "--exceedance", "0.001", "0.003"])
check(p.returncode == 0, "porous_calibrate.py exits 0: " + p.stderr.strip()[-300:])
res = json.load(open(os.path.join(cal, "calibration_tool.json")))
check(res["bonds"] == len(expect), f"every directed bond sampled ({res['bonds']} vs {len(expect)})")
for c in res["cases"]:
    k = int(np.floor(c["exceedance"] * len(expect)))
    s0 = expect[len(expect) - 1 - k]
    check(abs(c["critical_stretch"] - s0) < 1e-12, f"s0 at p = {c['exceedance']}: {c['critical_stretch']} vs {s0}")
    check(near(c["fracture_energy"], 6 * E * m * h * s0**2 / 5, 1e-9), "G0 = 6Eδ s0²/5")
with h5py.File(os.path.join(cal, "solid", "particles_000000.h5"), "a") as f:
    f["particles/damage"][0] = 0.5
p = run(["/usr/bin/python3", os.path.join(TOOLS, "porous_calibrate.py"), cal])
check(p.returncode != 0 and "damaged" in p.stderr, "a damaged snapshot is refused")

# ---------------------------------------------------------------- porous_ensemble.py
ens = os.path.join(args.work, "ens")
scene = os.path.join(args.work, "scene.toml")
with open(scene, "w") as f:
    f.write('[[participant]]\nname = "fluid"\nprogram = "fsi-fluid"\nranks = 1\n')
cmd = ["/usr/bin/python3", os.path.join(TOOLS, "porous_ensemble.py"), scene, "--out", ens, "--seeds", "1", "2", "3",
       "--porosity", "0.6", "0.7", "--g0", "5", "--jobs", "2", "--set", "coupling.window=0.5",
       "--runner", "/usr/bin/python3 " + os.path.join(HERE, "fake_run.py")]
p = run(cmd)
check(p.returncode == 0, "porous_ensemble.py exits 0: " + p.stderr.strip()[-300:])
for por in (0.6, 0.7):
    path = os.path.join(ens, f"ensemble_p{por:g}_g5.csv")
    data = np.genfromtxt(path, delimiter=",", names=True)
    t = data["t"]
    check(np.allclose(data["porosity_mean"], por + 0.02 * t, rtol=0, atol=1e-14), f"mean porosity, φ = {por}")
    check(np.allclose(data["porosity_std"], 0.01 * t, rtol=0, atol=1e-14), f"std porosity (ddof 1), φ = {por}")
    check(np.allclose(data["permeability_mean"], 1e-6 * (1 + 2 * t), rtol=1e-13), "mean permeability")
    check(np.all(data["seeds"] == 3), "3 seeds")
ov = open(os.path.join(ens, "p0.7_g5_s2", "overrides.txt")).read().split()
check("solid.shape[0].seed=2" in ov and "solid.shape[0].porosity=0.7" in ov
      and "solid.fracture_energy=5.0" in ov, "per-case overrides " + " ".join(ov))
check(os.path.getsize(os.path.join(ens, "ensemble.png")) > 1000, "ensemble.png written")
p = run(cmd[:5] + ["--out", ens + "_fail", "--seeds", "1", "4"] + cmd[9:])
check(p.returncode == 1 and "p0.6_g5_s4 failed" in p.stderr, "a failing case is reported (exit 1)")
d1 = np.genfromtxt(os.path.join(ens + "_fail", "ensemble_p0.6_g5.csv"), delimiter=",", names=True)
check(np.all(d1["seeds"] == 1) and np.all(d1["porosity_std"] == 0), "statistics of the remaining seed")

# The G0 axis as calibration exceedances: the calibrating phase's settings rewritten per case.
with open(scene, "a") as f:
    f.write('\n[[schedule]]\nstart = 0.0\n\n[[schedule]]\nstart = 1.0\n'
            'settings = ["solid.breaking=true", "solid.calibrate_exceedance=0.001"]\n')
p = run(["/usr/bin/python3", os.path.join(TOOLS, "porous_ensemble.py"), scene, "--out", ens + "_e", "--seeds", "1",
         "--porosity", "0.6", "--exceedance", "0.003", "--set", "coupling.window=0.5",
         "--runner", "/usr/bin/python3 " + os.path.join(HERE, "fake_run.py")])
check(p.returncode == 0, "porous_ensemble.py --exceedance exits 0: " + p.stderr.strip()[-300:])
ov = open(os.path.join(ens + "_e", "p0.6_e0.003_s1", "overrides.txt")).read().split()
check('schedule[1].settings=["solid.breaking=true",' in ov and '"solid.calibrate_exceedance=0.003"]' in ov,
      "the calibrating phase's exceedance rewritten: " + " ".join(ov))
check(os.path.exists(os.path.join(ens + "_e", "ensemble_p0.6_e0.003.csv")), "ensemble_p0.6_e0.003.csv written")

# ---------------------------------------------------------------- steady_end.py
st = os.path.join(args.work, "steady")
os.makedirs(st)
dt, tau, tol = 0.01, 0.1, 1e-3
with open(os.path.join(st, "history.csv"), "w") as f:
    f.write("window,t0,t1,phase,fluid.permeability\n")
    for n in range(151):
        t1 = n * dt
        f.write(f"{n},{max(0.0, t1 - dt)!r},{t1!r},{0 if n < 120 else 1},{1.0 + np.exp(-t1 / tau)!r}\n")
p = run(["/usr/bin/python3", os.path.join(TOOLS, "steady_end.py"), st, "--tolerance", str(tol), "--span", str(tau),
         "--json", os.path.join(st, "steady.json")])
check(p.returncode == 0, "steady_end.py exits 0: " + p.stderr.strip()[-300:])
row = json.load(open(os.path.join(st, "steady.json")))[0]
t_star = tau * np.log((np.e - 1 - tol) / tol)
check(row["t"] is not None and t_star <= row["t"] < t_star + dt, f"steady at the first edge past {t_star:.4f} s: {row['t']}")
check(near(row["value"], 1.0 + np.exp(-row["t"] / tau), 1e-12), "the value there")
check(near(row["difference_from_last"], (row["value"] - (1.0 + np.exp(-1.19 / tau))) / (1.0 + np.exp(-1.19 / tau)), 1e-9),
      "against the phase's last value (window 119, t = 1.19 s)")
p = run(["/usr/bin/python3", os.path.join(TOOLS, "steady_end.py"), st, "--metric", "fluid.nothing"])
check(p.returncode == 1 and "no column" in p.stderr, "a missing column is refused")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
