"""Verification scenes whose checks live in a verification program rather than in the scene's
[[verification]] table: ./fsi run runs that program so the user gets metrics.json with the same
checks as its ctest (tests/verification/solid, tests/verification/fluid).

- solid_<case>.toml with a [verify] section is run by verify_solid_<case> (SCENE OUT [--set]...),
  on the ranks its ctest uses;
- fluid_<name>.toml runs fsi-fluid as usual, then fluid_verify runs the ctest cases that read that
  scene (the cases read the scene by name from the scene's directory and take no --set).
"""
import json
import os

SOLID_RANKS = {"decomposition": 2, "fracture_energy": 1}
FLUID_CASES = {"fluid_tgv": ["tgv"], "fluid_poiseuille": ["poiseuille", "startup"],
               "fluid_channel_inout": ["developing"], "fluid_bc_combos": ["divergence"]}


def stem(scene_path):
    return os.path.splitext(os.path.basename(scene_path))[0]


# Scenes whose case is checked by a program of another name (one program, several scenes).
SOLID_PROGRAMS = {"qs_block": "qs_equilibrium", "qs_cantilever": "qs_equilibrium", "qs_contact": "qs_equilibrium"}


def solid_program(scene_path, doc, bindir):
    """(program path, ranks) for a solid [verify] scene, or None for any other scene."""
    if "verify" not in doc:
        return None
    name = stem(scene_path)
    case = name[len("solid_"):] if name.startswith("solid_") else None
    program = SOLID_PROGRAMS.get(case, case)
    exe = os.path.join(bindir, f"verify_solid_{program}") if case else None
    if not exe or not os.path.isfile(exe):
        raise LookupError(f"'{scene_path}' has a [verify] section but no verification program "
                          f"(expected bin/verify_solid_<case> for a scene named solid_<case>.toml)")
    return exe, SOLID_RANKS.get(case, 1)


def fluid_cases(scene_path):
    return FLUID_CASES.get(stem(scene_path), [])


def merge_metrics(out, parts, scene_name):
    """Joins each case's metrics.json (out/verify/<case>/) into out/metrics.json, checks prefixed
    by the case; passed only if every case passed."""
    checks, values, passed, wall = [], {}, True, 0.0
    for case in parts:
        path = os.path.join(out, "verify", case, "metrics.json")
        if not os.path.isfile(path):
            passed = False
            checks.append(dict(name=f"{case}.ran", value=0, reference=1, tolerance=0, kind="equal", passed=False))
            continue
        with open(path) as f:
            m = json.load(f)
        passed = passed and bool(m.get("passed"))
        wall += float(m.get("wall_time_s", 0.0))
        for c in m.get("checks", []):
            checks.append(dict(c, name=f"{case}.{c.get('name')}"))
        for k, v in m.get("values", {}).items():
            values[f"{case}.{k}"] = v
    doc = dict(scene=scene_name, passed=passed and bool(checks), wall_time_s=wall, checks=checks, values=values)
    tmp = os.path.join(out, "metrics.json.tmp")
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=2)
    os.replace(tmp, os.path.join(out, "metrics.json"))
    return doc["passed"]
