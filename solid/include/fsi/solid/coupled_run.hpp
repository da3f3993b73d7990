#pragma once
// fsi-solid as a coupled participant (a scene with [coupling]; docs/protocol.md). Per Advance
// window [t0, t1]: receive the fluid's tractions t ("traction:3", Pa, by marker id; a marker
// without an entry — e.g. new crack surface, or the first window — gets none), apply them to the
// surface particles as external force density F_h = t A_h / V_h (DESIGN.md §4), advance
// t0 -> t1 with velocity Verlet in equal substeps ≤ min(max_dt, stable dt), and send this rank's
// surface markers (position:3, velocity:3, normal:3, area:1 — whatever send_fields asks, in its
// order). Implicit windows save the state in memory at iteration 0 and restore it before later
// iterations (SolidSolver::save_state, solver.hpp). Checkpoint / Restore use the solid's own
// checkpoint file (DIR/<name>.bin). Stop writes particles (HDF5/XDMF) and
// OUT/<name>/interface_r<rank>.csv (the markers with the tractions of the last window) and reports
// metrics: max_displacement, broken_bonds, force_x/y/z (Σ t A of the last window), impulse_x/y/z
// (Σ over windows of that force times the window), momentum_x/y/z (Σ ρ V v: equal to the impulse
// for a free solid at rest initially), markers, markers_loaded, substeps_total, marker_updates
// (surface-marker recomputations: none while the solid is frozen or unchanged), t_final.
// Schedule phases may set "breaking" = true|false, "calibrate_exceedance" = p (s0 and G0
// from the current bond stretches, calibration.hpp; docs/porous-results.md) and "dynamics" =
// dynamic|quasi-static (the integrator from that phase on) (Advance.settings);
// other keys are an error. Every window's metrics (porosity of the medium box, mean damage,
// broken bonds, force on the medium, critical stretch) also go to OUT/<name>/window_metrics.csv.
namespace fsi::solid {

// True when argv names a readable scene with a [coupling] section (fsi-solid then joins a
// coupled run instead of running alone).
bool coupled_launch(int argc, char** argv);

// The whole coupled program (arguments as every poroFSI program: fsi/program_args.hpp): the
// solid is a fsi::CoupledSolver run by fsi::serve (by id: each rank its own markers). Returns
// the exit status (fsi/exit_status.hpp); a dead coupler ends the process via
// exit_without_finalize.
int coupled_main(int argc, char** argv);

}  // namespace fsi::solid
