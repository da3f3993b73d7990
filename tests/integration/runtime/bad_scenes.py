#!/usr/bin/env python3
"""Bad scene files give a clear error naming the key, file and line, a non-zero exit, and no
output directory at all."""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_bad_scenes", os.path.join(a.work, "metrics.json"))
base = open(r.scene("configs/verification/oscillator.toml")).read()


def line_of(text, needle):
    return text.splitlines().index(needle) + 1


cases = {
    # name: (scene text, substrings the error must contain)
    "unknown_key": (base.replace("window = 0.05     # s", "window = 0.05\nwindw = 0.1"),
                    ["unknown key 'coupling.windw'", "did you mean 'window'"]),
    "unknown_participant_key": (base.replace("mass = 1\n", "mass = 1\nmas = 2\n"), ["unknown key 'mass1.mas'"]),
    "wrong_type": (base.replace("window = 0.05     # s", "window = \"fast\""), ["coupling.window", "expected a number"]),
    "negative_window": (base.replace("window = 0.05     # s", "window = -0.01"), ["coupling.window", "out of range"]),
    "missing_program": (base.replace('program = "fsi-oscillator"\nrole = "solid"', 'program = "fsi-nosuch"\nrole = "solid"'),
                        ["fsi-nosuch", "not found"]),
    "unknown_scheme": (base.replace('scheme = "serial-implicit"', 'scheme = "serial-implict"'),
                       ["did you mean 'serial-implicit'"]),
    "syntax": (base.replace("[coupling]", "[coupling"), ["syntax"]),
}
for name, (text, needles) in cases.items():
    path = os.path.join(a.work, name + ".toml")
    with open(path, "w") as f:
        f.write(text)
    rc, out, m, out_dir, _ = r.run(path, name + "_out")
    print(f"--- {name}: exit {rc}\n{out.strip()[-600:]}")
    rep.check(f"{name}_exit_nonzero", rc, 1, 0, "at_least")
    rep.check(f"{name}_no_output_dir", 0.0 if os.path.exists(out_dir) else 1.0, 1.0, 0, "equal")
    for n in needles:
        rep.check(f"{name}_message_has_{re.sub('[^a-z]+', '_', n.lower())}", 1.0 if n in out else 0.0, 1.0, 0, "equal")
    if name != "missing_program":
        rep.check(f"{name}_message_has_file_line", 1.0 if re.search(re.escape(path) + r":\d+", out) else 0.0, 1.0, 0,
                  "equal")
# the right line: unknown key on the line after 'window'
text = cases["unknown_key"][0]
path = os.path.join(a.work, "unknown_key.toml")
rc, out, *_ = r.run(path, "unknown_key_out2")
rep.check("unknown_key_line_number", 1.0 if f"{path}:{line_of(text, 'windw = 0.1')}:" in out else 0.0, 1.0, 0, "equal")
# an existing output directory is not overwritten without --force
os.makedirs(os.path.join(a.work, "exists"), exist_ok=True)
import subprocess  # noqa: E402
cmd = [c for c in r.command(r.scene("configs/verification/oscillator.toml"), os.path.join(a.work, "exists")) if c != "--force"]
proc = subprocess.run(cmd, capture_output=True, text=True)
rep.check("existing_out_dir_refused", 1.0 if proc.returncode != 0 and "exists" in proc.stderr else 0.0, 1.0, 0, "equal")
rep.finish()
