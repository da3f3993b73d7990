#pragma once
// fsi-fluid as a coupled participant (a scene with [coupling]; docs/protocol.md). Per Advance
// window [t0, t1] the fluid receives the solid's surface markers (replicated on every rank:
// position:3, velocity:3, normal:3, area:1), advances t0 -> t1 in equal steps no larger than
// max_dt and its own stable step, and sends back "traction:3" (Pa) at the markers of its own
// block (coupled_traction.hpp), ids preserved. Implicit windows save the state in memory at
// iteration 0 and restore it before later ones (same step count per iteration). Checkpoint /
// Restore use the fluid's HDF5 checkpoint (DIR/<name>.h5). Done.suggested_dt = the next stable
// step. Schedule-phase settings: none yet (any key is an error). The coupling is one-way for
// now: the markers do not act on the flow (no IBM yet).
// Outputs go to OUT/<name>/: history.csv (a row per fluid step; implicit windows repeat theirs),
// fields every output.fields_every steps, else once at Stop. Stop metrics: force_x/y/z (Σ t A of
// the last window), markers, steps_total, t_final, max_divergence, kinetic_energy, flow_rate.
// With [fluid.channel] on, every window's Done metrics and the Stop metrics also carry the
// channel results (channel_diagnostics.hpp; docs/porous-results.md), and every window's metrics
// go to OUT/<name>/window_metrics.csv.
#include "fsi/program_args.hpp"

namespace fsi::fluid {

// True when the scene given on the command line has a [coupling] section (then fsi-fluid joins
// a coupled run). False if the scene cannot be read (the standalone path reports that).
bool coupled_scene(const fsi::ProgramArgs& args);

// Validates the scene (--check: and exits), initialises MPI, joins the run and serves commands
// (the fluid is a fsi::CoupledSolver run by fsi::serve). Returns the exit status
// (fsi/exit_status.hpp); a dead coupler ends the process via exit_without_finalize.
int coupled_main(const fsi::ProgramArgs& args);

}  // namespace fsi::fluid
