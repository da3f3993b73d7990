#pragma once
// Homogeneous boundary rules of the elliptic solves, derived from the face conditions
// (fluid/NOTES-poisson.md): pressure correction φ and the velocity increments of implicit
// diffusion.
#include <array>

#include "fluid/bc.hpp"
#include "fluid/poisson.hpp"

namespace fsi::fluid {

// φ: Neumann at walls, free-slip and inflow; Dirichlet at outflow (p = 0 on the face).
std::array<AxisBc, 3> pressure_axis_bcs(const BoundaryConditions& bc);
// Velocity component c: tangential (cell-centred) — no-slip wall and inflow Dirichlet,
// free-slip and outflow Neumann; normal (face) — wall/free-slip/inflow Dirichlet on the face,
// outflow Neumann (mirror ghost).
std::array<AxisBc, 3> velocity_axis_bcs(const BoundaryConditions& bc, int c);

}  // namespace fsi::fluid
