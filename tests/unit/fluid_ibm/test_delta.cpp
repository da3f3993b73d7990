// Roma–Peskin–Berger 3-point delta: hand values, partition of unity and zero first moment (so a
// linear field interpolates exactly), support of 3 points, and the stencil's periodic wrap.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid/ibm_delta.hpp"

using namespace fsi::fluid;

namespace {
Grid serial_grid() {  // 8³ cells of the unit cube on one rank
  Grid g;
  g.n_global = {8, 8, 8};
  g.n_local = {8, 8, 8};
  g.length = {1.0, 1.0, 1.0};
  g.spacing = 0.125;
  return g;
}
}  // namespace

TEST(RomaDelta, HandValues) {
  EXPECT_NEAR(roma_phi(0.0), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(roma_phi(1.0), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(roma_phi(-1.0), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(roma_phi(0.5), 0.5, 1e-15);  // both branches: (1 + √(1/4))/3 = (5 − 1.5 − √(1/4))/6
  EXPECT_NEAR(roma_phi(1.5), 0.0, 1e-15);
  EXPECT_EQ(roma_phi(1.6), 0.0);
}

TEST(RomaDelta, MomentsOverThreeNearestPoints) {
  for (double s = -0.5; s <= 0.5; s += 0.037) {
    double m0 = 0.0, m1 = 0.0, m2 = 0.0;
    for (int j = -1; j <= 1; ++j) {
      const double r = j - s;
      m0 += roma_phi(r);
      m1 += r * roma_phi(r);
      m2 += roma_phi(r) * roma_phi(r);
    }
    EXPECT_NEAR(m0, 1.0, 1e-14) << s;
    EXPECT_NEAR(m1, 0.0, 1e-14) << s;
    EXPECT_NEAR(m2, 0.5, 1e-14) << s;  // Roma et al.'s third condition Σ φ² = 1/2
  }
}

TEST(DeltaStencil, LinearFieldExactAndPeriodicWrap) {
  const Grid g = serial_grid();
  const std::array<bool, 3> periodic{true, true, true};
  Field p(8, 8, 8), u(8, 8, 8);
  for (int k = 1; k <= 8; ++k)
    for (int j = 1; j <= 8; ++j)
      for (int i = 1; i <= 8; ++i) {
        p(i, j, k) = 1.0 + 2.0 * g.centre(0, i) - 3.0 * g.centre(1, j) + 0.5 * g.centre(2, k);
        u(i, j, k) = 1.0 + 2.0 * g.face(0, i) - 3.0 * g.centre(1, j) + 0.5 * g.centre(2, k);
      }
  const std::array<double, 3> x{0.41, 0.52, 0.33};
  const double exact = 1.0 + 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[2];
  EXPECT_NEAR(delta_stencil(g, periodic, x, -1).interpolate(p), exact, 1e-13);
  EXPECT_NEAR(delta_stencil(g, periodic, x, 0).interpolate(u), exact, 1e-13);
  // A point next to x = 0 wraps onto the last cells: constant field gives 1, indices valid.
  Field one(8, 8, 8);
  one.fill(1.0);
  const DeltaStencil w = delta_stencil(g, periodic, {0.01, 0.5, 0.5}, -1);
  EXPECT_NEAR(w.interpolate(one), 1.0, 1e-14);
  EXPECT_EQ(w.index[0][0], 8);  // centre at x = −Δ/2 is cell 8
  // Spreading a unit value and summing gives back 1 (the kernel conserves what it spreads).
  Field q(8, 8, 8);
  delta_stencil(g, periodic, {0.99, 0.02, 0.5}, 1).spread(q, 1.0);
  double sum = 0.0;
  for (int k = 1; k <= 8; ++k)
    for (int j = 1; j <= 8; ++j)
      for (int i = 1; i <= 8; ++i) sum += q(i, j, k);
  EXPECT_NEAR(sum, 1.0, 1e-14);
}

TEST(DeltaStencil, WallsCutTheSupport) {
  const Grid g = serial_grid();
  const DeltaStencil s = delta_stencil(g, {false, true, true}, {0.01, 0.5, 0.5}, 0);
  EXPECT_EQ(s.index[0][0], -1);  // face x = −Δ: outside
  EXPECT_EQ(s.index[0][1], -1);  // face x = 0: the wall's boundary value, not forced
  EXPECT_EQ(s.index[0][2], 1);
  EXPECT_TRUE(s.touches);
}
