#pragma once
// What the fluid carries from step to step (and what a checkpoint stores).
#include <cstdint>

#include "fluid/field.hpp"

namespace fsi::fluid {

struct FluidState {
  Velocity vel;      // m/s, ghosts valid after every step
  Field p;           // Pa, pressure at cell centres (ghosts valid)
  double time = 0.0;           // s
  std::int64_t step = 0;       // completed RK3 steps
  double mean_dpdx = 0.0;      // Pa/m, mean pressure gradient of the last step along the flow
                               // direction (constant flow rate: the gradient that held it)
  FluidState() = default;
  FluidState(int nx, int ny, int nz) : vel(nx, ny, nz), p(nx, ny, nz) {}
};

}  // namespace fsi::fluid
