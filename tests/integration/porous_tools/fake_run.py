#!/usr/bin/python3
"""Stand-in for tools/fsi_run.py in the ensemble test: takes SCENE --out DIR --force [--bin B]
--set K=V..., writes DIR/scene.toml and window_metrics.csv with porosity = P + 0.01 s t and
permeability = 1e-6 (1 + s t) (P, s from the overrides), and exits 3 for seed 4."""
import argparse
import os
import re
import sys

ap = argparse.ArgumentParser()
ap.add_argument("scene")
ap.add_argument("--out", required=True)
ap.add_argument("--force", action="store_true")
ap.add_argument("--bin")
ap.add_argument("--set", action="append", default=[])
a = ap.parse_args()
kv = dict(s.split("=", 1) for s in a.set)
seed = int(kv["solid.shape[0].seed"])
por = float(kv["solid.shape[0].porosity"])
assert ("solid.fracture_energy" in kv or any(k.startswith("schedule[") for k in kv)) and kv.get("coupling.window") == "0.5", kv
if seed == 4:
    sys.exit(3)
for d in ("fluid", "solid"):
    os.makedirs(os.path.join(a.out, d), exist_ok=True)
with open(os.path.join(a.out, "scene.toml"), "w") as f:
    f.write('[[participant]]\nname = "fluid"\nprogram = "fsi-fluid"\nranks = 1\n'
            '[[participant]]\nname = "solid"\nprogram = "fsi-solid"\nranks = 1\n'
            '[fluid]\nbulk_velocity = 0.1\nlength = [0.2, 0.1, 0.1]\nrho = 1000.0\n'
            '[fluid.channel]\ngrain_diameter = 0.01\n')
ts = [0.5 * i for i in range(1, 9)]
with open(os.path.join(a.out, "solid", "window_metrics.csv"), "w") as f:
    f.write("t,broken_bonds,porosity\n")
    for t in ts:
        f.write(f"{t!r},{10 * seed * t!r},{por + 0.01 * seed * t!r}\n")
with open(os.path.join(a.out, "fluid", "window_metrics.csv"), "w") as f:
    f.write("t,permeability\n")
    for t in ts:
        f.write(f"{t!r},{1e-6 * (1 + seed * t)!r}\n")
with open(os.path.join(a.out, "overrides.txt"), "w") as f:
    f.write("\n".join(a.set) + "\n")
