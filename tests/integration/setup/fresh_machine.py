#!/usr/bin/env python3
"""`./fsi setup` on a fresh machine, with stand-ins for dpkg-query and apt-get first on PATH:
packages reported missing are installed (apt-get update, then install with exactly those names,
status 0); nothing missing installs nothing; a failing apt-get gives a one-line reason and a
non-zero status. The launcher is copied alone into the work folder, so nothing is built."""
import os
import shutil
import stat
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import Report, args  # noqa: E402

a = args()
shutil.rmtree(a.work, ignore_errors=True)
stand_ins = os.path.join(a.work, "bin")
os.makedirs(stand_ins)
log = os.path.join(a.work, "apt.log")

# dpkg-query as on a fresh box: installed packages in the -f format, absent ones on stderr, status 1.
DPKG_QUERY = r'''#!/bin/sh
status=0
for p in "$@"; do
  case "$p" in -*|'${Package}'*) continue ;; esac
  if grep -qx "$p" "$FAKE_INSTALLED"; then printf '%s install ok installed\n' "$p"
  else echo "dpkg-query: no packages found matching $p" >&2; status=1; fi
done
exit $status
'''
APT_GET = r'''#!/bin/sh
echo "$*" >> "$FAKE_APT_LOG"
case "$*" in *"$FAKE_APT_FAIL"*) [ -n "$FAKE_APT_FAIL" ] && { echo "E: Unable to locate package" >&2; exit 100; } ;; esac
exit 0
'''
for name, text in (("dpkg-query", DPKG_QUERY), ("apt-get", APT_GET)):
    path = os.path.join(stand_ins, name)
    with open(path, "w") as f:
        f.write(text)
    os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)

launcher = os.path.join(a.root, "fsi")
packages = subprocess.run(["bash", "-c", f"source <(sed -n '/^PACKAGES=/,/)$/p' {launcher}); "
                           "printf '%s\\n' \"${PACKAGES[@]}\""], capture_output=True, text=True).stdout.split()
rep = Report("integration_setup_fresh_machine", os.path.join(a.work, "metrics.json"))
rep.check("package_list_read", len(packages) >= 10, True, 0, "equal")


def setup(installed, fail=""):
    inst = os.path.join(a.work, "installed.txt")
    with open(inst, "w") as f:
        f.write("".join(p + "\n" for p in installed))
    if os.path.exists(log):
        os.remove(log)
    env = dict(os.environ, PATH=stand_ins + os.pathsep + os.environ["PATH"], FAKE_INSTALLED=inst,
               FAKE_APT_LOG=log, FAKE_APT_FAIL=fail)
    proc = subprocess.run(["bash", launcher, "setup"], env=env, capture_output=True, text=True, timeout=60)
    calls = open(log).read().splitlines() if os.path.exists(log) else []
    return proc.returncode, proc.stdout + proc.stderr, calls


# Fresh box: three packages missing (the first, one in the middle, the last).
missing = [packages[0], packages[len(packages) // 2], packages[-1]]
rc, text, calls = setup([p for p in packages if p not in missing])
print(text)
rep.check("missing_exit_code", rc, 0, 0, "equal")
rep.check("missing_apt_update_first", bool(calls) and calls[0].split()[0] == "update", True, 0, "equal")
install = [c for c in calls if c.split()[0] == "install"]
named = [w for w in (install[0].split() if install else []) if not w.startswith("-") and w != "install"]
rep.check("missing_install_called_once", len(install), 1, 0, "equal")
rep.check("missing_install_names_exactly_missing", sorted(named) == sorted(missing), True, 0, "equal")

# Nothing missing: no apt-get call at all.
rc, text, calls = setup(packages)
rep.check("complete_exit_code", rc, 0, 0, "equal")
rep.check("complete_no_apt_calls", len(calls), 0, 0, "equal")

# apt-get install fails: a one-line reason naming the packages, non-zero status.
rc, text, calls = setup(packages[1:], fail="install")
print(text)
reason = [l for l in text.splitlines() if l.startswith("fsi: setup:")]
rep.check("apt_failure_nonzero", rc != 0, True, 0, "equal")
rep.check("apt_failure_one_line_reason", len(reason), 1, 0, "equal")
rep.check("apt_failure_names_package", bool(reason) and packages[0] in reason[0], True, 0, "equal")
rep.check("apt_failure_no_traceback", "Traceback" in text, False, 0, "equal")

# apt-get update fails (no network): a one-line reason, non-zero status, install never tried.
rc, text, calls = setup(packages[1:], fail="update")
rep.check("update_failure_nonzero", rc != 0, True, 0, "equal")
rep.check("update_failure_reason", any(l.startswith("fsi: setup: 'apt-get update' failed") for l in text.splitlines()),
          True, 0, "equal")
rep.check("update_failure_no_install", any(c.startswith("install") for c in calls), False, 0, "equal")
rep.finish()
