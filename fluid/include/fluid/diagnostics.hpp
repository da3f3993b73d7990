#pragma once
// Per-step scalars of history.csv (collective).
#include <mpi.h>

#include "fluid/bc.hpp"
#include "fluid/settings.hpp"
#include "fluid/state.hpp"

namespace fsi::fluid {

struct StepDiagnostics {
  double kinetic_energy = 0.0;   // m²/s², volume mean of |u|²/2 (face values)
  double max_divergence = 0.0;   // 1/s, max |∇·u|
  double flow_rate = 0.0;        // m³/s through the flow direction's cross-section
  double pressure_drop = 0.0;    // Pa: periodic: −mean dp/dx · L; else p(first plane) − p(last)
  double max_velocity_sum = 0.0; // m/s, max |u|+|v|+|w|
  double max_du_dt = 0.0;        // m/s², max over faces of |u^{n+1} − u^n|/Δt of the last step
                                 // (the steady-state measure; 0 before the first step)
};

// max over interior faces and components of |now − before| / dt (collective).
double max_velocity_rate(const Velocity& now, const Velocity& before, double dt, MPI_Comm comm);

StepDiagnostics diagnose(const FluidState& s, const Grid& grid, const BoundaryConditions& bc,
                         const FluidSettings& settings, MPI_Comm comm);

}  // namespace fsi::fluid
