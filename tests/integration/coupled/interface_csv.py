"""Reads the interface files fsi-solid writes at Stop in a coupled run (OUT/solid/interface_r*.csv):
one row per surface marker with its position, normal, area and the traction of the last window."""
import csv
import glob
import math
import os


def read(out, name="solid"):
    rows = []
    for path in sorted(glob.glob(os.path.join(out, name, "interface_r*.csv"))):
        with open(path) as f:
            rows += [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    return sorted(rows, key=lambda row: row["id"])


def max_traction_difference(a, b):
    """max |t_a − t_b| / max |t_a| over markers matched by id (nan if the id sets differ)."""
    if [r["id"] for r in a] != [r["id"] for r in b] or not a:
        return float("nan")
    scale = max(math.hypot(r["tx"], r["ty"], r["tz"]) for r in a)
    return max(math.dist((p["tx"], p["ty"], p["tz"]), (q["tx"], q["ty"], q["tz"])) for p, q in zip(a, b)) / scale
