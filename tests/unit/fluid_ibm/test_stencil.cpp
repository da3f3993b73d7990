// FlatStencil (the forcing loops' layout) against DeltaStencil (the reference kernel): on a
// block that is part of a larger grid (offset, points owned by other blocks), with walls and
// periodic wraps, for points anywhere in and near the block, interpolation and spreading of the
// three velocity components give the same numbers to the last bit (same terms, same order).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fluid/ibm_delta.hpp"
#include "fluid/ibm_stencil.hpp"

using namespace fsi::fluid;

namespace {

// Block [4, 10) × [0, 5) × [2, 9) of a 12 × 5 × 9 grid, Δ = 0.1: it has neighbours in x (each
// side), touches both y walls and the high z side; x and z periodic.
Grid block() {
  Grid g;
  g.n_global = {12, 5, 9};
  g.n_local = {6, 5, 7};
  g.offset = {4, 0, 2};
  g.spacing = 0.1;
  for (int d = 0; d < 3; ++d) g.length[d] = g.n_global[d] * g.spacing;
  return g;
}

void fill(Velocity& u, std::mt19937& rng) {
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  for (int c = 0; c < 3; ++c)
    for (std::size_t p = 0; p < u[c].size(); ++p) u[c].data()[p] = val(rng);
}

}  // namespace

TEST(FlatStencil, SameAsDeltaStencilToTheBit) {
  for (const bool periodic_x : {true, false}) {
    const Grid g = block();
    const std::array<bool, 3> periodic{periodic_x, false, true};
    std::mt19937 rng(7);
    Velocity u(6, 5, 7);
    fill(u, rng);
    Velocity ref = u, fast = u;
    std::uniform_real_distribution<double> x(-0.15, 1.35), y(-0.05, 0.55), z(-0.15, 1.05);
    int touching = 0, partial = 0;
    for (int n = 0; n < 2000; ++n) {
      const std::array<double, 3> p{x(rng), y(rng), z(rng)};
      const double amp[3] = {0.3 + 1e-3 * n, -0.7, 1.1};
      for (int c = 0; c < 3; ++c) {
        const DeltaStencil ds = delta_stencil(g, periodic, p, c);
        const FlatStencil st = flat_stencil(ds, g);
        bool all_points = true;
        for (const auto& dir : ds.index)
          for (int i : dir) all_points = all_points && i >= 0;
        touching += ds.touches;
        partial += ds.touches && !all_points;
        EXPECT_EQ(st.interpolate(u[c]), ds.interpolate(u[c])) << n << " component " << c;
        st.spread(fast[c], amp[c]);
        ds.spread(ref[c], amp[c]);
      }
    }
    EXPECT_GT(touching, 1500);
    EXPECT_GT(partial, 600);  // many supports are cut by walls or the block's sides
    for (int c = 0; c < 3; ++c)
      for (std::size_t q = 0; q < u[c].size(); ++q) ASSERT_EQ(fast[c].data()[q], ref[c].data()[q]) << c << " " << q;
  }
}
