#!/usr/bin/env python3
"""./fsi run: validate a scene with every program's own schema, then launch it.

Validation is a chain: fsi-coupler --check resolves the shared sections and the coupling,
then each participant program --check resolves its own section, each reading the previous
step's resolved scene. Only when every step passes is the output directory created, so a bad
scene leaves no partial output. The programs then run on the fully resolved scene.
"""
import argparse
import glob
import json
import os
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fsi_checks  # noqa: E402
from fsi_checks import CheckError  # noqa: E402
import fsi_verify  # noqa: E402
import fsi_estimate  # noqa: E402
from fsi_launch import Supervisor  # noqa: E402

CHECK_TIMEOUT_S = 120  # a program's --check reads one scene; longer means it is not checking


def die(msg, code=1):
    print(f"fsi run: {msg}", file=sys.stderr)
    sys.exit(code)


def program_path(bindir, program):
    return os.path.abspath(program) if os.sep in program else os.path.join(bindir, program)


def check_step(cmd, what, env, resolved=None):
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=CHECK_TIMEOUT_S, env=env)
    except subprocess.TimeoutExpired:
        die(f"{what} --check did not finish within {CHECK_TIMEOUT_S} s")
    except OSError as e:
        die(f"cannot run {what} ({cmd[0]}): {e.strerror}")
    if proc.returncode != 0:
        msg = (proc.stderr.strip() or proc.stdout.strip() or f"exit code {proc.returncode}")
        die(f"scene rejected by {what}:\n{msg}")
    if resolved and not os.path.isfile(resolved):
        die(f"{what} ({cmd[0]}) did not resolve the scene: is it a poroFSI program?")
    return proc.stdout


def resolve(args, bindir, tmp):
    coupler = os.path.join(bindir, "fsi-coupler")
    scene = os.path.abspath(args.scene)
    try:
        fsi_checks.program(coupler, "fsi-coupler")
        fsi_checks.scene_file(scene)
    except CheckError as e:
        die(str(e))
    sets = [x for kv in args.set for x in ("--set", kv)]
    step0 = os.path.join(tmp, "scene.0.toml")
    env = mpi_env(dict(os.environ), bindir)
    plan_json = check_step([coupler, scene, *sets, "--check", "--resolved", step0, "--plan"], "fsi-coupler", env,
                           step0)
    plan = json.loads(plan_json)
    for p in plan["participants"]:
        p["exe"] = program_path(bindir, p["program"])
        try:
            fsi_checks.participant_name(p["name"])
            fsi_checks.program(p["exe"], f"participant '{p['name']}'")
        except CheckError as e:
            die(str(e))
    # before any program builds its model (the solid's check builds the lattice)
    check_resolved(plan, step0, args)
    current = step0
    for i, p in enumerate(plan["participants"], start=1):
        exe = p["exe"]
        nxt = os.path.join(tmp, f"scene.{i}.toml")
        # errors name the user's file and line: check the original scene first, then resolve
        check_step([exe, scene, *sets, "--name", p["name"], "--check"], p["program"], env)
        check_step([exe, current, "--name", p["name"], "--check", "--resolved", nxt], p["program"], env, nxt)
        current = nxt
    return plan, current


def check_resolved(plan, resolved, args):
    """Checks that need the whole resolved scene and the launch plan."""
    try:
        scene = fsi_checks.load_toml(resolved)
        parts = plan["participants"]
        fsi_checks.run_length(scene, not plan["standalone"])
        fsi_checks.verification_metrics(scene, parts, os.path.abspath(args.scene))
        for p in parts:
            if os.path.basename(p["program"]) == "fsi-fluid":
                fsi_checks.fluid_decomposition(scene.get(p["name"], {}), p["ranks"])
        fsi_checks.memory(parts, scene)
        if args.restart:
            fsi_checks.restart_dir(os.path.abspath(args.restart),
                                   os.path.basename(parts[0]["program"]) if plan["standalone"] else None)
    except CheckError as e:
        die(str(e))
    return scene


def make_run_dir(out, args, resolved):
    try:
        fsi_checks.output_dir(out)
        if os.path.exists(out):
            if not args.force:
                raise CheckError(f"output directory '{out}' exists; use --force to replace it or --out for another")
            fsi_checks.replace_allowed(out, args.restart)
    except CheckError as e:
        die(str(e))
    try:
        if os.path.exists(out):
            shutil.rmtree(out)
        os.makedirs(out)
    except OSError as e:
        die(f"cannot create the output directory '{out}': {e.strerror}")
    target = os.path.join(out, "scene.toml")
    try:
        shutil.copy(resolved, target)
        target = os.path.join(out, fsi_checks.RUN_MARK)
        with open(target, "w") as f:
            f.write("a run directory of ./fsi run (./fsi run --force may replace it)\n")
    except OSError as e:
        shutil.rmtree(out, ignore_errors=True)  # nothing half-made stays behind
        die(f"cannot write {target}: {e.strerror or e}")


def mpirun_base(extra=()):
    return ["mpirun", "--oversubscribe", *extra]


def interrupted_early(signum, _frame):
    # before the run starts nothing needs stopping: the --check children share the signal
    die(f"{signal.Signals(signum).name} received before the run started; nothing was run", 128 + signum)


def main():
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, interrupted_early)
    ap = argparse.ArgumentParser(prog="./fsi run")
    ap.add_argument("scene")
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--launch", choices=["mpmd", "separate"])
    ap.add_argument("--restart", metavar="DIR", help="continue from the last complete checkpoint in DIR")
    ap.add_argument("--force", action="store_true", help="replace an existing run directory of ./fsi run")
    ap.add_argument("--skip-verify", action="store_true",
                    help="fluid verification scenes: run the scene only, not its verification cases")
    args = ap.parse_args()
    bindir = os.path.abspath(args.bin)
    out = os.path.abspath(args.out or os.path.join("out", os.path.splitext(os.path.basename(args.scene))[0]))
    solid_verify = verification_program(args, bindir)
    if solid_verify:
        sys.exit(run_solid_verification(args, bindir, out, *solid_verify))
    if args.launch:
        args.set.append(f"run.launch={args.launch}")
    with tempfile.TemporaryDirectory() as tmp:
        plan, resolved = resolve(args, bindir, tmp)
        scene_doc = fsi_checks.load_toml(resolved)
        make_run_dir(out, args, resolved)
    scene = os.path.join(out, "scene.toml")
    log = os.path.join(out, "run.log")
    env = mpi_env(dict(os.environ), bindir, plan["launch"] == "separate" and not plan["standalone"])
    env.pop("FSI_ENDPOINT", None)
    env["FSI_RUN_TOKEN"] = secrets.token_hex(16)
    common = [scene, "--out", out] + (["--restart", os.path.abspath(args.restart)] if args.restart else [])
    parts = plan["participants"]
    if plan["standalone"]:
        p = parts[0]
        cmds = [mpirun_base() + ["-np", str(p["ranks"]), p["exe"], *common, "--name", p["name"]]]
        rc = Supervisor(log, env).run(cmds, [p["program"]])
        cases = [] if args.skip_verify or args.restart else fsi_verify.fluid_cases(args.scene)
        if rc == 0 and cases and os.path.basename(p["program"]) == "fsi-fluid":
            rc = run_fluid_verification(args, bindir, out, log, env, cases)
        sys.exit(rc)
    fsi_estimate.announce(scene_doc)  # "estimate: N windows, ~T (fluid a, solid b)" (tools/fsi_estimate.py)
    # Control channel: an ipc socket in the run directory (loopback only); ipc paths are limited
    # to ~107 bytes, so long directories fall back to /tmp.
    sock = os.path.join(out, "control.sock")
    if len(sock) > 100:
        sock = os.path.join(tempfile.gettempdir(), f"fsi-{env['FSI_RUN_TOKEN'][:12]}.sock")
    env["FSI_ENDPOINT"] = "ipc://" + sock
    coupler = os.path.join(bindir, "fsi-coupler")
    # a program hung before MPI_Init blocks every MPI_Init of an MPMD job, so the coupler's own
    # registration timeout never starts: the launcher applies it (plus start-up time)
    start = dict(start_timeout=float(scene_doc.get("run", {}).get("register_timeout", 60.0)) + 10.0,
                 start_marker=b" registered (",
                 participants={p["name"]: os.path.basename(p["program"]) for p in parts})
    names = [f"{os.path.basename(p['program'])} (participant '{p['name']}')" for p in parts]
    if plan["launch"] == "mpmd":
        cmd = mpirun_base() + ["-np", "1", coupler, *common]
        for p in parts:
            cmd += [":", "-np", str(p["ranks"]), p["exe"], *common, "--name", p["name"]]
        ranks = [("fsi-coupler", 1)] + [(n, p["ranks"]) for n, p in zip(names, parts)]
        rc = Supervisor(log, env, ranks, **start).run([cmd], ["the MPMD launch"])
        remove_unfinished_checkpoints(out, log)
        sys.exit(rc)
    # Separate launches joined through ompi-server (DESIGN.md §7).
    uri = os.path.join(out, "ompi-server.uri")
    server = subprocess.Popen(["ompi-server", "--no-daemonize", "-r", uri], start_new_session=True, env=env)
    rc = 1
    try:
        for _ in range(200):
            if os.path.exists(uri) and os.path.getsize(uri) > 0:
                break
            if server.poll() is not None:
                die(f"ompi-server exited with status {server.returncode} before writing {uri}")
            time.sleep(0.05)
        else:
            die("ompi-server did not start within 10 s")
        extra = ["--ompi-server", f"file:{uri}"]
        cmds = [mpirun_base(extra) + ["-np", "1", coupler, *common, "--launch", "separate"]]
        for p in parts:
            cmds.append(mpirun_base(extra) + ["-np", str(p["ranks"]), p["exe"], *common, "--name", p["name"],
                                              "--launch", "separate"])
        rc = Supervisor(log, env, **start).run(cmds, ["fsi-coupler"] + names)
        remove_unfinished_checkpoints(out, log)
    finally:
        server.terminate()
        try:
            server.wait(timeout=5)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait()
    sys.exit(rc)


def remove_unfinished_checkpoints(out, log):
    """Checkpoint directories still named *.partial when the job has ended were never finished:
    mpirun ends a job at its first failing process, which can kill the coupler before it removes
    the one being written. Only complete checkpoints stay (the run.log says what went)."""
    for d in sorted(glob.glob(os.path.join(out, "checkpoints", "*.partial"))):
        shutil.rmtree(d, ignore_errors=True)
        try:
            with open(log, "a") as f:
                f.write(f"fsi run: removed the unfinished checkpoint {d}\n")
        except OSError:
            pass  # a full disk keeps the note out of run.log; the directory is gone all the same


def verification_program(args, bindir):
    """(program, ranks) when the scene is a solid [verify] scene, else None."""
    try:
        fsi_checks.scene_file(os.path.abspath(args.scene))
        doc = fsi_checks.load_toml(args.scene)
    except CheckError as e:
        die(str(e))
    except (OSError, ValueError):
        return None  # the coupler's check reports the syntax error with its line
    if "solid" not in doc or "participant" in doc or "coupling" in doc:
        return None
    try:
        return fsi_verify.solid_program(args.scene, doc, bindir)
    except LookupError as e:
        die(str(e))


def run_solid_verification(args, bindir, out, exe, ranks):
    """A solid [verify] scene: its verification program runs the case and writes metrics.json."""
    if args.restart or args.launch:
        die("a solid verification scene ([verify]) takes neither --restart nor --launch")
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "scene.toml")
        shutil.copy(args.scene, copy)
        make_run_dir(out, args, copy)
    env = mpi_env(dict(os.environ), bindir)
    sets = [x for kv in args.set for x in ("--set", kv)]
    cmd = mpirun_base() + ["-np", str(ranks), exe, os.path.abspath(args.scene), out, *sets]
    rc = Supervisor(os.path.join(out, "run.log"), env).run([cmd], [os.path.basename(exe)])
    verdict(out, rc)
    return rc


def run_fluid_verification(args, bindir, out, log, env, cases):
    """A fluid verification scene: after the run, the ctest cases that read this scene."""
    exe = os.path.join(bindir, "fluid_verify")
    if not os.path.isfile(exe):
        die(f"{exe} not found: build the tests too (./fsi build)")
    cmds = [mpirun_base() + ["-np", "1", exe, c, os.path.dirname(os.path.abspath(args.scene)),
                             os.path.join(out, "verify", c)] for c in cases]
    rcs = [Supervisor(log, env).run([c], [f"fluid_verify {case}"]) for c, case in zip(cmds, cases)]
    interrupted = [r for r in rcs if r >= 128]
    if interrupted:
        return interrupted[0]
    passed = fsi_verify.merge_metrics(out, cases, fsi_verify.stem(args.scene))
    verdict(out, 0 if passed else 1)
    return 0 if passed else 1


def verdict(out, rc):
    path = os.path.join(out, "metrics.json")
    if os.path.isfile(path):
        with open(path) as f:
            m = json.load(f)
        n_fail = sum(not c.get("passed") for c in m.get("checks", []))
        print(f"fsi run: verification {'passed' if m.get('passed') else 'FAILED'}: "
              f"{len(m.get('checks', [])) - n_fail} checks passed, {n_fail} failed ({path})", flush=True)
    elif rc < 128:
        print(f"fsi run: no metrics.json written (exit status {rc})", file=sys.stderr)


def mpi_env(env, bindir, separate=False):
    """Open MPI on one host, oversubscription and root allowed (DESIGN.md §7, docs/sockets.md):
    ranks of one job talk over shared memory (btl self,vader: no TCP listener); separately
    launched jobs also need the TCP btl, restricted to lo. Every process of the run preloads
    libfsi_loopback_bind.so, which moves Open MPI's wildcard listeners (mpirun's out-of-band
    channel, ompi-server, the TCP btl) to 127.0.0.1 / [::1]."""
    env.update(OMPI_MCA_btl_tcp_if_include="lo", OMPI_MCA_oob_tcp_if_include="lo",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_btl="self,vader,tcp" if separate else "self,vader")
    shim = os.path.join(os.path.dirname(bindir), "lib", "libfsi_loopback_bind.so")
    if not os.path.isfile(shim):
        die(f"{shim} not found: build first (./fsi build)")
    env["LD_PRELOAD"] = ":".join(x for x in (shim, env.get("LD_PRELOAD", "")) if x)
    # an ASan build insists on being first in the preload list; the shim only wraps bind()
    env["ASAN_OPTIONS"] = ":".join(x for x in (env.get("ASAN_OPTIONS", ""), "verify_asan_link_order=0") if x)
    return env


if __name__ == "__main__":
    main()
