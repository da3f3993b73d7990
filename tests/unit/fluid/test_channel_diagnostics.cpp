// Channel diagnostics (fluid/channel_diagnostics.hpp) on a manufactured field: p linear in x,
// u a Poiseuille profile in y. The plane pressures are exact (cell-centre planes), Q is the
// midpoint sum of the parabola, U h Lz (1 + Δ²/(2h²)) exactly, and k = Q L μ/(S Δp) follows.
// Run on 1 and 2 ranks, with the blocks split along x (planes on either side of and at a
// block edge) and along z.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "fluid/channel_diagnostics.hpp"

using namespace fsi::fluid;

namespace {
constexpr double kH = 0.01;            // Δ
constexpr int kN[3] = {12, 8, 4};      // cells
constexpr double kU = 0.1, kG = 40.0;  // bulk velocity (m/s), −dp/dx (Pa/m)

// Rank r of P owns a contiguous block along `axis`.
Grid split_grid(int axis) {
  int r = 0, p = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  MPI_Comm_size(MPI_COMM_WORLD, &p);
  Grid g;
  g.spacing = kH;
  for (int d = 0; d < 3; ++d) {
    g.n_global[d] = kN[d];
    g.length[d] = kN[d] * kH;
    g.n_local[d] = kN[d];
  }
  const int n = kN[axis];
  const int lo = n * r / p, hi = n * (r + 1) / p;
  g.offset[axis] = lo;
  g.n_local[axis] = hi - lo;
  for (int d = 0; d < 3; ++d) {
    g.at_lo[d] = g.offset[d] == 0;
    g.at_hi[d] = g.offset[d] + g.n_local[d] == kN[d];
  }
  return g;
}

FluidState manufactured(const Grid& g) {
  FluidState s(g.n_local[0], g.n_local[1], g.n_local[2]);
  const double h = kN[1] * kH;
  for (int k = 0; k <= g.n_local[2] + 1; ++k)
    for (int j = 0; j <= g.n_local[1] + 1; ++j)
      for (int i = 0; i <= g.n_local[0] + 1; ++i) {
        const double y = g.centre(1, j);
        s.p(i, j, k) = 5.0 - kG * g.centre(0, i);
        s.vel.u(i, j, k) = 6.0 * kU * y * (h - y) / (h * h);
      }
  return s;
}
}  // namespace

TEST(ChannelDiagnostics, ExactOnAManufacturedFieldOnAnyDecomposition) {
  const double h = kN[1] * kH, lz = kN[2] * kH, mu = 1.0;
  const double q_exact = kU * h * lz * (1.0 + kH * kH / (2.0 * h * h));
  for (int axis : {0, 2})
    for (double x_up : {0.031, 0.06, 0.0605}) {
      const Grid g = split_grid(axis);
      const FluidState s = manufactured(g);
      ChannelPlanes planes;
      planes.x_upstream = x_up;
      planes.x_downstream = 0.089;
      planes.length = 0.04;
      planes.area = h * lz;
      planes.diameter = 0.005;
      const ChannelMetrics m = channel_metrics(s, g, mu, planes, false, MPI_COMM_WORLD);
      const double xu = (std::floor(x_up / kH) + 0.5) * kH, xd = 0.085;
      EXPECT_NEAR(m.x_upstream_used, xu, 1e-15);
      EXPECT_NEAR(m.x_downstream_used, xd, 1e-15);
      EXPECT_NEAR(m.p_upstream, 5.0 - kG * xu, 1e-12);
      EXPECT_NEAR(m.p_downstream, 5.0 - kG * xd, 1e-12);
      EXPECT_NEAR(m.pressure_drop, kG * (xd - xu), 1e-12);
      EXPECT_NEAR(m.flow_rate, q_exact, 1e-15 * 1e3);
      const double k = q_exact * planes.length * mu / (planes.area * kG * (xd - xu));
      EXPECT_NEAR(m.permeability / k, 1.0, 1e-12) << "axis " << axis << " x_up " << x_up;
      EXPECT_NEAR(m.permeability_d2 / (k / 25e-6), 1.0, 1e-12);
    }
}

TEST(ChannelDiagnostics, PeriodicChannelAddsTheDrivingGradient) {
  const Grid g = split_grid(0);
  FluidState s(g.n_local[0], g.n_local[1], g.n_local[2]);  // periodic p = 0, u = 0
  s.mean_dpdx = -kG;
  ChannelPlanes planes{0.031, 0.089, 0.04, 0.0032, 0.0};
  const ChannelMetrics m = channel_metrics(s, g, 1e-3, planes, true, MPI_COMM_WORLD);
  EXPECT_NEAR(m.pressure_drop, kG * (0.085 - 0.035), 1e-12);
}

TEST(ChannelDiagnostics, NoPressureDropGivesNaNNotInfinity) {
  const Grid g = split_grid(0);
  FluidState s(g.n_local[0], g.n_local[1], g.n_local[2]);
  ChannelPlanes planes{0.02, 0.1, 0.04, 0.0032, 0.0};
  const ChannelMetrics m = channel_metrics(s, g, 1e-3, planes, false, MPI_COMM_WORLD);
  EXPECT_TRUE(std::isnan(m.permeability));
  EXPECT_TRUE(std::isnan(m.permeability_d2));
  EXPECT_EQ(m.flow_rate, 0.0);
}
