#pragma once
// Normal-probe tractions (Wang, Vanella & Balaras 2019; DESIGN.md §4). From each marker's
// nominal surface point R a probe of length L (default 2Δ) along the outward normal n̂ ends at
// the tip T = R + L n̂. p and u are interpolated with the Roma delta at the 8 points T ± Δ/2
// (2×2×2 stencil of spacing Δ centred at T); values at T are their means, gradients at T
// central differences. Then
//   ∂p/∂n|_T = ∇p·n̂,  ∂p/∂n|_R = −ρ (dV_h/dt)·n̂  (wall moving with the marker, viscous part
//   neglected),  p_R = p_T − (L/2)(∂p/∂n|_R + ∂p/∂n|_T)   (trapezoid along the probe),
//   ∂u/∂n|_R = 2(u_T − V_h)/L − ∂u/∂n|_T     (parabola through V_h at R, u_T and its slope at T),
//   ∇u|_R = ∂u/∂n|_R ⊗ n̂                      (the wall moves with the marker; the wall's own
//                                              tangential derivatives are neglected),
//   t = −p_R n̂ + μ(∇u + ∇uᵀ)_R · n̂,
// in the global frame, Pa. DESIGN.md §4 takes the viscous part from ∇u at T (linear profile);
// on the Stokes sphere array at D/Δ = 16 (c = 0.125) that gave a probe drag 30% below the IBM
// drag (the shear 2Δ from the wall is about half the wall shear), the parabola 9% below
// (tests/verification/fluid_ibm). The pressure includes the mean driving gradient of a periodic box
// (TractionSampler's convention). Every rank sums over the grid points it owns; shared probes
// are summed across ranks, so all ranks get every marker's traction.
#include <span>
#include <vector>

#include "fluid/coupled_traction.hpp"
#include "fluid/grid.hpp"
#include "fluid/ibm_markers.hpp"
#include "fluid/ibm_shared_sum.hpp"
#include "fluid/settings.hpp"
#include "fluid/state.hpp"

namespace fsi::fluid {

class Decomposition;

class NormalProbe {
 public:
  // length in grid spacings Δ (> 0).
  NormalProbe(const Decomposition& decomp, const Grid& grid, const FluidSettings& fluid, double length);

  // Tractions at every marker of m (the same set on every rank) from the state's p and u
  // (interior values only). Collective; allocates only when the marker count grows.
  void probe(const FluidState& s, const MarkerSet& m);

  std::span<const Vec3> tractions() const { return traction_; }    // Pa, per marker
  std::span<const double> wall_pressure() const { return p_wall_; }  // Pa, p_R per marker
  double length() const { return length_; }                          // m

 private:
  Grid grid_;
  std::array<bool, 3> periodic_{};
  MPI_Comm comm_;
  double rho_, mu_, length_;
  TractionSampler sampler_;  // owns() and the mean pressure gradient
  SharedSum shared_;
  std::vector<char> touches_;
  std::vector<double> values_;  // 32 per marker: p, u, v, w at the 8 stencil points
  std::vector<Vec3> traction_;
  std::vector<double> p_wall_;
};

}  // namespace fsi::fluid
