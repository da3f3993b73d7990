#!/usr/bin/env python3
"""Bad input that only the launcher can see is refused before the output directory exists, with a
one-line reason and no traceback: the scene path (directory, FIFO, device, huge file), program
paths, participant names, run length, verification metrics (owner and key), fluid decomposition, integers beyond 32 bits, a memory
estimate, restart directories, output paths (under /proc, below a file, too long) and --force
on directories ./fsi run did not make."""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "lib"))
from fsi_testlib import ENV, Report, Runner, args  # noqa: E402

a = args()
r = Runner(a.root, a.bin, a.work)
rep = Report("runtime_validate", os.path.join(a.work, "metrics.json"))
osc = r.scene("configs/verification/oscillator.toml")
tgv = r.scene("configs/verification/fluid_tgv.toml")
osc_text = open(osc).read()


def write(name, text):
    path = os.path.join(a.work, name + ".toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def launch(scene, out, sets=(), extra=(), force=True):
    cmd = [c for c in r.command(scene, out, sets) if force or c != "--force"] + list(extra)
    proc = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=120)
    return proc.returncode, proc.stdout + proc.stderr


def refused(name, scene, needles, sets=(), extra=(), out=None, force=True):
    out = out or os.path.join(a.work, name + "_out")
    rc, text = launch(scene, out, sets, extra, force)
    print(f"--- {name}: exit {rc}\n{text.strip()[-500:]}")
    key = re.sub("[^a-z0-9]+", "_", name.lower())
    rep.check(f"{key}_exit_nonzero", rc, 1, 0, "at_least")
    rep.check(f"{key}_no_traceback", 0.0 if "Traceback" in text else 1.0, 1.0, 0, "equal")
    for n in needles:
        rep.check(f"{key}_says_{re.sub('[^a-z0-9]+', '_', n.lower())}", 1.0 if n in text else 0.0, 1.0, 0, "equal")
    return out, text


def no_dir(name, out):
    rep.check(f"{name}_no_output_dir", 0.0 if os.path.exists(out) else 1.0, 1.0, 0, "equal")


# the scene path
os.makedirs(os.path.join(a.work, "adir"), exist_ok=True)
fifo = os.path.join(a.work, "fifo.toml")
os.mkfifo(fifo)
big = os.path.join(a.work, "big.toml")
with open(big, "wb") as f:
    f.truncate(64 << 20)
for name, path, needle in (("scene_directory", os.path.join(a.work, "adir"), "is a directory"),
                           ("scene_fifo", fifo, "not a regular file"),
                           ("scene_dev_zero", "/dev/zero", "not a regular file"),
                           ("scene_huge", big, "bytes"),
                           ("scene_missing", os.path.join(a.work, "nosuch.toml"), "not found")):
    out, _ = refused(name, path, [needle])
    no_dir(name, out)

# programs and participant names
for name, prog, needle in (("program_missing", "/nonexistent/fsi-x", "not found"),
                           ("program_directory", a.work, "is a directory"),
                           ("program_not_porofsi", "/bin/true", "not a poroFSI program")):
    scene = write(name, osc_text.replace('program = "fsi-oscillator"\nrole = "solid"',
                                         f'program = "{prog}"\nrole = "solid"'))
    out, _ = refused(name, scene, [needle, "mass1"])
    no_dir(name, out)
scene = write("name_path", osc_text.replace('name = "mass2"', 'name = "/tmp/x"').replace("[mass2]", '["/tmp/x"]'))
out, _ = refused("name_path", scene, ["/tmp/x", "safe identifier"])
no_dir("name_path", out)

# run length, decomposition, integer range, memory
out, _ = refused("window_beyond_end", osc, ["coupling.window", "longer than run.end_time"],
                 ["run.end_time=0.01", "coupling.window=0.05"])
no_dir("window_beyond_end", out)
out, _ = refused("window_count", osc, ["windows", "at most"], ["run.end_time=1e8", "coupling.window=0.05"])
no_dir("window_count", out)
tgv_text = open(tgv).read()
scene = write("fluid_ranks", '[[participant]]\nname = "fluid"\nprogram = "fsi-fluid"\nranks = 2\nrole = "fluid"\n\n'
              + tgv_text.replace("[fluid]\n", "[fluid]\ndecomposition = [2, 2]\n", 1))
out, _ = refused("fluid_decomposition", scene, ["decomposition", "needs 4 ranks", "has 2"])
no_dir("fluid_decomposition", out)
out, _ = refused("int_beyond_32bit", osc, ["checkpoint.every", "out of range"], ["checkpoint.every=4294967297"])
no_dir("int_beyond_32bit", out)
out, text = refused("memory", tgv, ["GiB", "this machine has"], ["fluid.grid=[100000,100000,100000]",
                                                                  "fluid.length=[1.0,1.0,1.0]"])
no_dir("memory", out)
# the solid's particles and bonds, coupled and alone: refused before fsi-solid --check builds the lattice
for name, rel in (("memory_solid_coupled", "configs/verification/coupled_startup_free_block.toml"),
                  ("memory_solid_alone", "configs/verification/solid_run.toml")):
    out, text = refused(name, r.scene(rel), ["GiB", "solid ", "this machine has"], ["solid.spacing=1e-5"])
    no_dir(name, out)

# verification metrics of no participant
out, _ = refused("metric_unknown_participant", write("metric_p", osc_text.replace('metric = "mass2.error_max"',
                                                                                'metric = "mass3.error_max"')),
                 ["mass3.error_max", "PARTICIPANT.KEY"])
no_dir("metric_unknown_participant", out)
out, _ = refused("metric_unknown_coupler", write("metric_c", osc_text.replace('metric = "mass2.error_max"',
                                                                            'metric = "coupler.bogus"')),
                 ["coupler.bogus", "coupler.windows"])
no_dir("metric_unknown_coupler", out)
# a key the participant's program does not report (a typo; a metric of another configuration),
# at the metric's line, with the keys it does report
block_path = r.scene("configs/verification/coupled_startup_free_block.toml")
block_text = open(block_path).read()
metric_line = block_text.splitlines().index('metric = "solid.markers_loaded"') + 1
for name, bad, needles in (("metric_unknown_key", "solid.markers_loadd", ["does not report 'markers_loadd'",
                                                                         "markers_loaded, max_displacement"]),
                           ("metric_other_configuration", "solid.porosity",
                            ["does not report 'porosity'", "solid.medium_min/medium_max"]),
                           ("metric_fluid_key", "fluid.permeability", ["fsi-fluid (participant 'fluid')",
                                                                      "[fluid.channel]", "kinetic_energy"])):
    scene = write(name, block_text.replace('metric = "solid.markers_loaded"', f'metric = "{bad}"'))
    out, _ = refused(name, scene, [f"{scene}:{metric_line}", f"metric '{bad}'"] + needles)
    no_dir(name, out)
# a metric set with --set has no line: the table is named instead
out, _ = refused("metric_from_set", block_path, [f"{block_path}: [[verification]] #1", "'bogus'"],
                 ['verification[0].metric="solid.bogus"'])
no_dir("metric_from_set", out)

# schedule settings a participant does not know: refused by its --check, at the entry's line
for who, needle in (("solid", "fsi-solid knows the phase setting"), ("fluid", "fsi-fluid knows the phase setting")):
    scene = write(f"phase_{who}", block_text + f'\n[[schedule]]\nstart = 0.0\nsettings = ["{who}.bogus=1"]\n')
    line = len(block_text.splitlines()) + 4  # the settings line
    out, _ = refused(f"phase_setting_{who}", scene, [needle, f"{scene}:{line}"])
    no_dir(f"phase_setting_{who}", out)
# a known setting with a value it does not take
scene = write("phase_solid_dynamics", block_text + '\n[[schedule]]\nstart = 0.0\nsettings = ["solid.dynamics=static"]\n')
out, _ = refused("phase_setting_solid_dynamics_value", scene,
                 ["solid.dynamics must be dynamic or quasi-static", f"{scene}:{len(block_text.splitlines()) + 4}"])
no_dir("phase_setting_solid_dynamics_value", out)

# restart sources
empty = os.path.join(a.work, "empty_run")
os.makedirs(empty)
out, _ = refused("restart_missing", osc, ["--restart", "not a directory"],
                 extra=["--restart", os.path.join(a.work, "nosuch")])
no_dir("restart_missing", out)
out, _ = refused("restart_incomplete", osc, ["no checkpoints"], extra=["--restart", empty])
no_dir("restart_incomplete", out)
os.makedirs(os.path.join(empty, "checkpoints", "window_000000010.partial"))
out, _ = refused("restart_partial_only", osc, ["no complete checkpoint"], extra=["--restart", empty])

# output paths
afile = os.path.join(a.work, "afile")
open(afile, "w").close()
refused("out_under_proc", osc, ["/proc"], out="/proc/fsi_out")
refused("out_below_file", osc, ["is a file"], out=os.path.join(afile, "sub"))
out, _ = refused("out_too_long", osc, ["longer than 255"], out=os.path.join(a.work, "x" * 300))

# --force replaces only run directories, never the restart source or a directory holding it
foreign = os.path.join(a.work, "foreign")
os.makedirs(foreign)
open(os.path.join(foreign, "precious.txt"), "w").close()
refused("force_foreign", osc, ["not created by ./fsi run"], out=foreign)
rep.check("force_foreign_kept", 1.0 if os.path.exists(os.path.join(foreign, "precious.txt")) else 0.0, 1.0, 0,
          "equal")
short = ["run.end_time=0.5", "coupling.window=0.05", "checkpoint.on_stop=true"]
rc, text, _, src, _ = r.run(osc, "source", short)
rep.check("source_run_exit_code", rc, 0, 0, "equal")
refused("force_restart_source", osc, ["restart source"], short, ["--restart", src], out=src)
refused("force_restart_parent", osc, ["restart source"], short, ["--restart", src], out=a.work)
rep.check("restart_source_kept", 1.0 if os.path.exists(os.path.join(src, "scene.toml")) else 0.0, 1.0, 0, "equal")
rc, text = launch(osc, src, short)
rep.check("force_replaces_run_dir", rc, 0, 0, "equal")
rc, text = launch(osc, src, short, force=False)
rep.check("existing_refused_without_force", 1.0 if rc != 0 and "--force" in text else 0.0, 1.0, 0, "equal")
# a coupled fluid's fixed time step above its stable limit (viscous: 0.1375 Δ²/ν = 5.4e-4 s for
# the sphere-array scene's explicit diffusion) is refused before the run, as a standalone run does
sphere = os.path.join(a.root, "configs", "verification", "coupled_sphere_array.toml")
out, _ = refused("coupled_fluid_dt", sphere, ["fsi-fluid", "fluid.dt = 0.005 s exceeds the"],
                 ['fluid.diffusion="explicit"'])
no_dir("coupled_fluid_dt", out)

rep.finish()
