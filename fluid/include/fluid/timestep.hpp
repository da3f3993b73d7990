#pragma once
// Time-step limits (CaNS `chkdt`): convective √3 / max(|u|+|v|+|w|)/Δ and, with explicit
// diffusion, viscous 1.65/12 Δ²/ν (stability bounds of RK3 with 2nd-order central
// differences, DESIGN.md §4). Collective over the communicator.
#include <mpi.h>

#include "fluid/bc.hpp"
#include "fluid/field.hpp"
#include "fluid/grid.hpp"

namespace fsi::fluid {

struct DtLimits {
  double convective = 0.0;  // s (infinity at rest)
  double viscous = 0.0;     // s (infinity with implicit diffusion)
  double min() const { return convective < viscous ? convective : viscous; }
  const char* binding() const { return convective < viscous ? "convective" : "viscous"; }
};

// max over faces of |u| + |v| + |w| (collective).
double max_velocity_sum(const Velocity& vel, MPI_Comm comm);
// Largest |u| + |v| + |w| of a moving wall (0 without): a lid drives the flow next to it at its
// own speed from the first step on, before the interior velocity shows it.
double wall_velocity_sum(const BoundaryConditions& bc);
DtLimits dt_limits(const Velocity& vel, const Grid& grid, double nu, bool explicit_diffusion,
                   MPI_Comm comm);
DtLimits dt_limits_for_speed(double velocity_sum, const Grid& grid, double nu,
                             bool explicit_diffusion);

}  // namespace fsi::fluid
