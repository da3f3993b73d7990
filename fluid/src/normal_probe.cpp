#include "fluid/normal_probe.hpp"

#include <algorithm>

#include "fluid/decomposition.hpp"
#include "fluid/ibm_delta.hpp"
#include "fsi/error.hpp"

namespace fsi::fluid {

namespace {
constexpr int kPoints = 8, kWidth = 4 * kPoints;  // p, u, v, w at the 2×2×2 stencil points
}

NormalProbe::NormalProbe(const Decomposition& decomp, const Grid& grid, const FluidSettings& fluid,
                         double length)
    : grid_(grid), periodic_(decomp.periodic()), comm_(decomp.cart()), rho_(fluid.rho),
      mu_(fluid.rho * fluid.nu), length_(length * grid.spacing), sampler_(grid, fluid, decomp.periodic()),
      shared_(decomp.cart()) {
  if (!(length > 0.0)) throw fsi::UserError("fluid.ibm.probe_length must be > 0 (grid spacings)");
}

void NormalProbe::probe(const FluidState& s, const MarkerSet& m) {
  const std::size_t n = m.size();
  const double h = grid_.spacing;
  touches_.assign(n, 0);
  values_.assign(n * kWidth, 0.0);
  traction_.assign(n, Vec3{});
  p_wall_.assign(n, 0.0);
  const double dpdx = sampler_.mean_gradient(s);
  const int flow = sampler_.flow_dir();
  for (std::size_t q = 0; q < n; ++q) {
    double* v = &values_[q * kWidth];
    // The 8 points take 2 coordinates per direction: their stencils share 2 × 2 triples per
    // direction ([bit][face]), 12 instead of 96.
    DeltaTriple triple[3][2][2];
    for (int d = 0; d < 3; ++d)
      for (int b = 0; b < 2; ++b) {
        const double xd = m.position[q][d] + length_ * m.normal[q][d] + (b ? 0.5 : -0.5) * h;
        for (int face = 0; face < 2; ++face) triple[d][b][face] = delta_triple(grid_, periodic_[d], xd, d, face);
      }
    for (int k = 0; k < kPoints; ++k) {
      Vec3 x;
      for (int d = 0; d < 3; ++d)
        x[d] = m.position[q][d] + length_ * m.normal[q][d] + ((k >> d) & 1 ? 0.5 : -0.5) * h;
      // stagger c (−1 = centre): direction d takes its face triple when d == c
      auto stencil = [&](int c) {
        return delta_stencil(triple[0][k & 1][c == 0], triple[1][(k >> 1) & 1][c == 1], triple[2][(k >> 2) & 1][c == 2]);
      };
      const DeltaStencil sp = stencil(-1);
      if (sp.touches) {
        touches_[q] = 1;
        v[4 * k] = sp.interpolate(s.p);
        // The owner adds the mean driving gradient (unwrapped position) once.
        if (sampler_.owns(x)) v[4 * k] += dpdx * x[flow];
      }
      for (int c = 0; c < 3; ++c) {
        const DeltaStencil su = stencil(c);
        if (su.touches) {
          touches_[q] = 1;
          v[4 * k + 1 + c] = su.interpolate(s.vel[c]);
        }
      }
    }
  }
  shared_.set_items(touches_, kWidth);
  shared_.reduce(values_);
  for (std::size_t q = 0; q < n; ++q) {
    Vec3 tip;
    for (int d = 0; d < 3; ++d) tip[d] = m.position[q][d] + length_ * m.normal[q][d];
    if (!sampler_.owns(tip)) continue;  // one rank assembles, the sum below shares it
    const double* v = &values_[q * kWidth];
    // Gradients at T: mean of the 4 differences across the stencil in each direction.
    double grad[4][3] = {};  // [p, u, v, w][d]
    for (int k = 0; k < kPoints; ++k)
      for (int f = 0; f < 4; ++f)
        for (int d = 0; d < 3; ++d) grad[f][d] += ((k >> d) & 1 ? 0.25 : -0.25) * v[4 * k + f] / h;
    double p_tip = 0.0;
    for (int k = 0; k < kPoints; ++k) p_tip += v[4 * k] / kPoints;
    const Vec3& nn = m.normal[q];
    double dpdn_tip = 0.0, dpdn_wall = 0.0;
    for (int d = 0; d < 3; ++d) {
      dpdn_tip += grad[0][d] * nn[d];
      if (!m.acceleration.empty()) dpdn_wall -= rho_ * m.acceleration[q][d] * nn[d];
    }
    const double p_r = p_tip - 0.5 * length_ * (dpdn_wall + dpdn_tip);
    p_wall_[q] = p_r;
    // Velocity gradient at R: the wall moves with the marker, so only the normal derivative is
    // taken from the flow, from the parabola through V_h at R and u_T with slope ∂u/∂n|_T at T:
    // ∂u/∂n|_R = 2(u_T − V_h)/L − ∂u/∂n|_T, g = ∂u/∂n|_R ⊗ n̂.
    double g[3][3];
    for (int c = 0; c < 3; ++c) {
      double u_tip = 0.0, dudn_tip = 0.0;
      for (int k = 0; k < kPoints; ++k) u_tip += v[4 * k + 1 + c] / kPoints;
      for (int d = 0; d < 3; ++d) dudn_tip += grad[1 + c][d] * nn[d];
      const double dudn_wall = 2.0 * (u_tip - m.velocity[q][c]) / length_ - dudn_tip;
      for (int d = 0; d < 3; ++d) g[c][d] = dudn_wall * nn[d];
    }
    for (int c = 0; c < 3; ++c) {
      double visc = 0.0;
      for (int d = 0; d < 3; ++d) visc += (g[c][d] + g[d][c]) * nn[d];
      traction_[q][c] = -p_r * nn[c] + mu_ * visc;
    }
  }
  if (n > 0) {
    MPI_Allreduce(MPI_IN_PLACE, traction_.data(), int(3 * n), MPI_DOUBLE, MPI_SUM, comm_);
    MPI_Allreduce(MPI_IN_PLACE, p_wall_.data(), int(n), MPI_DOUBLE, MPI_SUM, comm_);
  }
}

}  // namespace fsi::fluid
