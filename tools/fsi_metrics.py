"""The end-of-run metrics each poroFSI participant program reports (CoupledSolver::finish, sent
with the Stop reply; the coupler writes them to metrics.json as NAME.key), so ./fsi run can
refuse a [[verification]] metric no participant reports before the run starts.

Where they come from:
- fsi-fluid: fluid/src/coupled_run.cpp (stop_metrics, channel_window_metrics) and
  fluid/src/coupled_interface.cpp (CoupledInterface::window_metrics);
- fsi-solid: solid/src/coupled_run.cpp (finish_impl, medium_window_metrics);
- fsi-rigid: rigid/src/coupled_rigid.cpp (finish);
- fsi-oscillator: oscillator/src/oscillator_solver.cpp (finish).
integration_runtime_scenes compares these sets with what every shipped coupled scene reports,
so a metric added to a program without an entry here (or removed) fails that test.
"""
import os

XYZ = ("x", "y", "z")


def _axes(*stems):
    return [f"{s}_{a}" for s in stems for a in XYZ]


FLUID = _axes("force", "traction_force") + ["markers", "steps_total", "t_final", "max_divergence",
                                            "kinetic_energy", "flow_rate", "step_seconds"]
FLUID_IBM = _axes("ibm_force", "ibm_torque") + ["slip_max", "slip_rms", "forcing_seconds"]
FLUID_PROBE = _axes("probe_force") + ["probe_seconds"]
FLUID_CHANNEL = ["channel_flow_rate", "channel_p_upstream", "channel_p_downstream", "channel_pressure_drop",
                 "permeability"]
SOLID = _axes("force", "impulse", "momentum", "medium_force") + [
    "markers_loaded", "markers", "max_displacement", "broken_bonds", "substeps_total", "marker_updates",
    "t_final", "critical_stretch"]
SOLID_MEDIUM = ["porosity", "particles_in_box", "mean_damage", "particles_removed", "removed_volume"]
# solid.dynamics = "quasi-static", in the scene or as a phase setting (solid/src/coupled_run.cpp
# quasi_static_metrics): the mechanisms
# treated (solid/include/fsi/solid/mechanisms.hpp) and the solve totals.
SOLID_QS = ["mechanism_particles", "mechanism_volume", "mechanism_particles_start", "mechanism_under_constrained",
            "mechanism_ball_joints", "qs_solves", "qs_skipped", "qs_passes_total", "qs_residual_max",
            "qs_break_cap_hits"]
SOLID_CALIBRATION = ["calibration_exceedance", "calibrated_s0", "calibrated_fracture_energy"]
RIGID = _axes("force", "torque", "impulse") + ["markers", "t_final"]
OSCILLATOR = ["error_max", "x_final", "v_final", "x_exact_final", "error_final", "substeps_total", "t_final"]


def _setting_scheduled(scene, key):
    return any(str(s).split("=", 1)[0].strip() == key
               for entry in scene.get("schedule", []) for s in entry.get("settings", []))


def _gather(base, groups):
    """base + the keys of every group whose condition holds; the others with what they need."""
    have, why = list(base), {}
    for keys, on, need in groups:
        if on:
            have.extend(keys)
        else:
            why.update(dict.fromkeys(keys, need))
    return have, why


def _fluid(scene, name):
    """fsi-fluid reads its own sections by their literal names ([fluid.interface], [fluid.channel])."""
    fluid = scene.get("fluid", {})
    ibm = bool(fluid.get("interface", {}).get("immersed_boundary", True))
    ch = fluid.get("channel", {})
    channel = float(ch.get("x_downstream", 0.0)) > float(ch.get("x_upstream", 0.0))
    probe = ibm and fluid.get("interface", {}).get("traction", "probe") == "probe"
    return _gather(FLUID, ((FLUID_IBM, ibm, "fluid.interface.immersed_boundary = true"),
                           (FLUID_PROBE, probe, 'fluid.interface.immersed_boundary = true and traction = "probe"'),
                           (FLUID_CHANNEL, channel, "[fluid.channel] with x_downstream > x_upstream"),
                           (["permeability_d2"], channel and float(ch.get("grain_diameter", 0.0)) > 0,
                            "[fluid.channel] with x_downstream > x_upstream and grain_diameter > 0")))


def _solid(scene, name):
    """fsi-solid reads [solid] by its literal name; phase settings carry the participant's name."""
    solid = scene.get("solid", {})
    box = bool(solid.get("medium_min") or solid.get("medium_max")) or any(
        s.get("kind") == "porous" and s.get("op", "add") != "subtract" for s in solid.get("shape", []))
    calibrated = _setting_scheduled(scene, f"{name}.calibrate_exceedance")
    qs = solid.get("dynamics", "dynamic") == "quasi-static" or _setting_scheduled(scene, f"{name}.dynamics")
    return _gather(SOLID, ((SOLID_MEDIUM, box, "solid.medium_min/medium_max or a porous [[solid.shape]]"),
                           (SOLID_QS, qs, f'solid.dynamics = "quasi-static" or a [[schedule]] setting {name}.dynamics'),
                           (SOLID_CALIBRATION, calibrated,
                            f"a [[schedule]] setting {name}.calibrate_exceedance")))


REPORTERS = {
    "fsi-fluid": _fluid,
    "fsi-solid": _solid,
    "fsi-rigid": lambda scene, name: (list(RIGID), {}),
    "fsi-oscillator": lambda scene, name: (list(OSCILLATOR), {}),
}


def reported(program, scene, name):
    """(metrics the participant reports in this scene, {metric: what it needs} for those it would
    report in another configuration), or None for a program whose metrics are not known here
    (a participant written by the user, docs/protocol.md §7)."""
    fn = REPORTERS.get(os.path.basename(program))
    return fn(scene, name) if fn else None
