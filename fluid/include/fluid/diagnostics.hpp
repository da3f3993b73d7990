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
};

StepDiagnostics diagnose(const FluidState& s, const Grid& grid, const BoundaryConditions& bc,
                         const FluidSettings& settings, MPI_Comm comm);

}  // namespace fsi::fluid
