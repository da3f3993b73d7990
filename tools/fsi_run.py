#!/usr/bin/env python3
"""./fsi run: validate a scene with every program's own schema, then launch it.

Validation is a chain: fsi-coupler --check resolves the shared sections and the coupling,
then each participant program --check resolves its own section, each reading the previous
step's resolved scene. Only when every step passes is the output directory created, so a bad
scene leaves no partial output. The programs then run on the fully resolved scene.
"""
import argparse
import json
import os
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def die(msg, code=1):
    print(f"fsi run: {msg}", file=sys.stderr)
    sys.exit(code)


def program_path(bindir, program):
    if os.sep in program:
        return os.path.abspath(program)
    path = os.path.join(bindir, program)
    if not os.path.exists(path):
        return None
    return path


def check_step(cmd, what):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        msg = (proc.stderr.strip() or proc.stdout.strip() or f"exit code {proc.returncode}")
        die(f"scene rejected by {what}:\n{msg}")
    return proc.stdout


def resolve(args, bindir, tmp):
    coupler = os.path.join(bindir, "fsi-coupler")
    if not os.path.exists(coupler):
        die(f"{coupler} not found: build first (./fsi build)")
    scene = os.path.abspath(args.scene)
    if not os.path.exists(scene):
        die(f"scene file '{args.scene}' not found")
    sets = [x for kv in args.set for x in ("--set", kv)]
    step0 = os.path.join(tmp, "scene.0.toml")
    plan_json = check_step([coupler, scene, *sets, "--check", "--resolved", step0, "--plan"], "fsi-coupler")
    plan = json.loads(plan_json)
    current = step0
    for i, p in enumerate(plan["participants"], start=1):
        exe = program_path(bindir, p["program"])
        if exe is None:
            die(f"participant '{p['name']}': program '{p['program']}' not found in {bindir} "
                f"(set participant.program to a built program or a path)")
        p["exe"] = exe
        nxt = os.path.join(tmp, f"scene.{i}.toml")
        # errors name the user's file and line: check the original scene first, then resolve
        check_step([exe, scene, *sets, "--name", p["name"], "--check"], p["program"])
        check_step([exe, current, "--name", p["name"], "--check", "--resolved", nxt], p["program"])
        current = nxt
    return plan, current


def mpirun_base(extra=()):
    return ["mpirun", "--oversubscribe", *extra]


class RunLog:
    """run.log: a failed write (a full disk) is reported once, in one line naming the file; the
    programs' output then goes on to the terminal only and the run ends non-zero."""

    def __init__(self, path):
        self.path, self.failed = path, None
        try:
            self.f = open(path, "ab")
        except OSError as e:
            self.f = None
            self._fail(e)

    def _fail(self, e):
        self.failed = e.strerror or str(e)
        print(f"fsi run: cannot write {self.path}: {self.failed} (output goes on to the terminal only)",
              file=sys.stderr, flush=True)

    def write(self, data):
        if self.f is None:
            return
        try:
            self.f.write(data)
            self.f.flush()
        except OSError as e:
            self.f = None
            self._fail(e)

    def close(self):
        if self.f is not None:
            try:
                self.f.close()
            except OSError as e:
                self._fail(e)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def run_logged(cmds, log, env):
    """Starts every command, streams their output to the terminal and the log, returns the
    first non-zero exit code (or 0; 1 when run.log could not be written). When one fails, the
    others get SIGTERM, then SIGKILL."""
    procs = []
    with RunLog(log) as logf:
        for c in cmds:
            print("+ " + " ".join(c), flush=True)
            logf.write(("+ " + " ".join(c) + "\n").encode())
            procs.append(subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                                          start_new_session=True))
        import selectors
        sel = selectors.DefaultSelector()
        for p in procs:
            os.set_blocking(p.stdout.fileno(), False)
            sel.register(p.stdout, selectors.EVENT_READ)
        open_streams = len(procs)
        first_fail = 0
        failed_at = None
        while open_streams:
            for key, _ in sel.select(timeout=0.5):
                data = key.fileobj.read()
                if not data:
                    sel.unregister(key.fileobj)
                    open_streams -= 1
                    continue
                sys.stdout.buffer.write(data)
                sys.stdout.flush()
                logf.write(data)
            for p in procs:
                rc = p.poll()
                if rc not in (None, 0) and not first_fail:
                    first_fail, failed_at = rc, time.time()
            if failed_at and time.time() - failed_at > 15:
                for p in procs:
                    if p.poll() is None:
                        os.killpg(p.pid, signal.SIGKILL)
        for c, p in zip(cmds, procs):
            p.wait()
            if p.returncode and not first_fail:
                first_fail = p.returncode
            if p.returncode:
                print(f"fsi run: '{os.path.basename(c[c.index('-np') + 2])} ...' exited with status {p.returncode}"
                      f" (see {log})", file=sys.stderr)
    if logf.failed and not first_fail:
        first_fail = 1
    return first_fail


def main():
    ap = argparse.ArgumentParser(prog="./fsi run")
    ap.add_argument("scene")
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--launch", choices=["mpmd", "separate"])
    ap.add_argument("--restart", metavar="DIR", help="continue from the last complete checkpoint in DIR")
    ap.add_argument("--force", action="store_true", help="replace an existing output directory")
    args = ap.parse_args()
    bindir = os.path.abspath(args.bin)
    if args.launch:
        args.set.append(f"run.launch={args.launch}")
    out = os.path.abspath(args.out or os.path.join("out", os.path.splitext(os.path.basename(args.scene))[0]))
    with tempfile.TemporaryDirectory() as tmp:
        plan, resolved = resolve(args, bindir, tmp)
        if os.path.exists(out):
            if not args.force:
                die(f"output directory '{out}' exists; use --force to replace it or --out for another")
            if args.restart and os.path.abspath(args.restart) == out:
                die("--restart DIR must differ from the output directory (the run writes a new one)")
            shutil.rmtree(out)
        target = out
        try:
            os.makedirs(out)
            target = os.path.join(out, "scene.toml")
            shutil.copy(resolved, target)
        except OSError as e:
            shutil.rmtree(out, ignore_errors=True)  # nothing half-made stays behind
            die(f"cannot write {target}: {e.strerror or e}")
    scene = os.path.join(out, "scene.toml")
    log = os.path.join(out, "run.log")
    env = dict(os.environ)
    # Open MPI on loopback only, oversubscription allowed, root allowed (DESIGN.md §7).
    env.update(OMPI_MCA_btl_tcp_if_include="lo", OMPI_MCA_oob_tcp_if_include="lo",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_btl="self,vader,tcp")
    env.pop("FSI_ENDPOINT", None)
    env["FSI_RUN_TOKEN"] = secrets.token_hex(16)
    common = [scene, "--out", out] + (["--restart", os.path.abspath(args.restart)] if args.restart else [])
    parts = plan["participants"]
    if plan["standalone"]:
        p = parts[0]
        cmds = [mpirun_base() + ["-np", str(p["ranks"]), p["exe"], *common, "--name", p["name"]]]
        sys.exit(run_logged(cmds, log, env))
    # Control channel: an ipc socket in the run directory (loopback only); ipc paths are limited
    # to ~107 bytes, so long directories fall back to /tmp.
    sock = os.path.join(out, "control.sock")
    if len(sock) > 100:
        sock = os.path.join(tempfile.gettempdir(), f"fsi-{env['FSI_RUN_TOKEN'][:12]}.sock")
    env["FSI_ENDPOINT"] = "ipc://" + sock
    coupler = os.path.join(bindir, "fsi-coupler")
    if plan["launch"] == "mpmd":
        cmd = mpirun_base() + ["-np", "1", coupler, *common]
        for p in parts:
            cmd += [":", "-np", str(p["ranks"]), p["exe"], *common, "--name", p["name"]]
        sys.exit(run_logged([cmd], log, env))
    # Separate launches joined through ompi-server (DESIGN.md §7).
    uri = os.path.join(out, "ompi-server.uri")
    server = subprocess.Popen(["ompi-server", "--no-daemonize", "-r", uri], start_new_session=True)
    try:
        for _ in range(100):
            if os.path.exists(uri) and os.path.getsize(uri) > 0:
                break
            time.sleep(0.05)
        else:
            die("ompi-server did not start")
        extra = ["--ompi-server", f"file:{uri}"]
        cmds = [mpirun_base(extra) + ["-np", "1", coupler, *common, "--launch", "separate"]]
        for p in parts:
            cmds.append(mpirun_base(extra) + ["-np", str(p["ranks"]), p["exe"], *common, "--name", p["name"],
                                              "--launch", "separate"])
        rc = run_logged(cmds, log, env)
    finally:
        server.terminate()
        server.wait()
    sys.exit(rc)


if __name__ == "__main__":
    main()
