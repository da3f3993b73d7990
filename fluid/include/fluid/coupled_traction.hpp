#pragma once
// Traction the fluid exerts on a surface with outward normal n at a point X (DESIGN.md §4):
//   t = (−p I + μ(∇u + ∇uᵀ)) · n,   μ = ρ ν,  Pa.
// p and the nine velocity gradients are interpolated trilinearly from the staggered grid at X:
//   p, ∂u_c/∂x_c     at cell centres,
//   ∂u_c/∂x_d (d≠c)  at the cell edges where u_c's faces meet d's faces (central differences
//                    between neighbouring u_c values, exact for a parabola in x_d).
// Near a block side where a stencil would need values beyond the ghost layer, the
// interpolation extrapolates linearly from the nearest two valid layers (still 2nd order).
// The pressure includes the mean driving gradient of a periodic channel (the fluid stores only
// the periodic part): p_phys = p + (dp/dx)_mean · x_flow, with x_flow measured from the domain's
// low face — so a constant pressure offset is part of the convention (it gives no net force on a
// closed surface).
// This is direct interpolation at the marker; the normal-probe method of Wang et al. and the
// immersed boundary (the solid acting on the flow) come with the IBM issue.
#include <array>

#include "fluid/grid.hpp"
#include "fluid/settings.hpp"
#include "fluid/state.hpp"

namespace fsi::fluid {

class TractionSampler {
 public:
  TractionSampler(const Grid& grid, const FluidSettings& settings,
                  const std::array<bool, 3>& periodic);

  // True when X lies in this rank's block (periodic coordinates wrapped into the domain, points
  // beyond a non-periodic domain face belong to the block at that face): exactly one rank owns
  // any point.
  bool owns(const std::array<double, 3>& x) const;
  // Traction at X (owned by this rank) with unit normal n. Ghosts of s must be valid.
  std::array<double, 3> traction(const FluidState& s, const std::array<double, 3>& x,
                                 const std::array<double, 3>& n) const;
  // Interpolated physical pressure and gradient tensor g[c][d] = ∂u_c/∂x_d at X.
  double pressure(const FluidState& s, const std::array<double, 3>& x) const;
  std::array<std::array<double, 3>, 3> gradient(const FluidState& s,
                                                const std::array<double, 3>& x) const;
  // Pa/m, the mean driving pressure gradient along the flow direction (not in s.p).
  double mean_gradient(const FluidState& s) const;
  int flow_dir() const { return settings_.flow_dir; }

 private:
  std::array<double, 3> wrap(const std::array<double, 3>& x) const;

  Grid grid_;
  FluidSettings settings_;
  std::array<bool, 3> periodic_{};
};

}  // namespace fsi::fluid
