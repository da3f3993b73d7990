// Decomposition extents, halo exchange and transposes checked against global-index values.
#include <gtest/gtest.h>
#include <mpi.h>

#include "fluid/decomposition.hpp"
#include "fluid/halo.hpp"
#include "fluid/transpose.hpp"
#include "ghosted_block.hpp"

using namespace fsi::fluid;

namespace {

double tag(int i, int j, int k) { return i + 1000.0 * j + 1.0e6 * k; }

// Sum of local sizes over ranks must equal the global cell count, in every stage.
TEST(Decomposition, StagesTileTheGrid) {
  Decomposition::Options o;
  o.cells = {13, 7, 9};
  o.periodic = {true, false, true};
  Decomposition d(MPI_COMM_WORLD, o);
  EXPECT_EQ(d.order()[2], 1);  // walls in y: tridiagonal axis y
  for (int s = 0; s < 3; ++s) {
    long long local = (long long)d.pencil(s).size(), total = 0;
    MPI_Allreduce(&local, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_EQ(total, 13LL * 7 * 9) << "stage " << s;
    EXPECT_EQ(d.pencil(s).n[std::size_t(d.order()[std::size_t(s)])],
              d.cells()[std::size_t(d.order()[std::size_t(s)])]);
  }
}

// A 2D grid (one cell in z) still decomposes over all ranks: P1 = ranks, P2 = 1.
TEST(Decomposition, SingleCellAxisGetsNoRanks) {
  Decomposition::Options o;
  o.cells = {16, 12, 1};
  o.periodic = {true, false, true};
  Decomposition d(MPI_COMM_WORLD, o);
  EXPECT_EQ(d.dims()[1], 1);
  EXPECT_EQ(d.pencil(0).n[2], 1);
}

TEST(Decomposition, DefaultOrderPicksAWallAxisForLines) {
  EXPECT_EQ(default_axis_order({true, false, true}), (Int3{0, 2, 1}));
  EXPECT_EQ(default_axis_order({false, true, true}), (Int3{1, 2, 0}));
  EXPECT_EQ(default_axis_order({true, true, false}), (Int3{0, 1, 2}));
  EXPECT_EQ(default_axis_order({true, true, true}), (Int3{0, 2, 1}));
  EXPECT_EQ(default_axis_order({true, false, true}, {64, 32, 1}), (Int3{0, 1, 2}));
  EXPECT_EQ(block_sizes(10, 3), (std::vector<int>{4, 3, 3}));
  EXPECT_EQ(block_offsets(10, 3), (std::vector<int>{0, 4, 7}));
}

class HaloTest : public ::testing::TestWithParam<std::array<bool, 3>> {};

// Ghosts of periodic axes hold the wrapped global neighbour (corners included), ghosts at
// walls keep their sentinel.
TEST_P(HaloTest, GhostsHoldGlobalNeighbours) {
  Decomposition::Options o;
  o.cells = {6, 8, 10};
  o.periodic = GetParam();
  Decomposition d(MPI_COMM_WORLD, o);
  const Extent& e = d.home();
  fsi::fluid::test::Block f(e.n[0], e.n[1], e.n[2]);
  f.fill(-1.0);
  for (int k = 1; k <= e.n[2]; ++k)
    for (int j = 1; j <= e.n[1]; ++j)
      for (int i = 1; i <= e.n[0]; ++i)
        f(i, j, k) = tag(e.lo[0] + i - 1, e.lo[1] + j - 1, e.lo[2] + k - 1);
  Halo halo(d);
  halo.exchange(f);
  int bad = 0;
  for (int k = 0; k <= e.n[2] + 1; ++k)
    for (int j = 0; j <= e.n[1] + 1; ++j)
      for (int i = 0; i <= e.n[0] + 1; ++i) {
        Int3 g{e.lo[0] + i - 1, e.lo[1] + j - 1, e.lo[2] + k - 1};
        bool outside = false;
        for (int a = 0; a < 3; ++a) {
          const int n = o.cells[std::size_t(a)];
          int& x = g[std::size_t(a)];
          if (x < 0 || x >= n) {
            if (o.periodic[std::size_t(a)])
              x = (x + n) % n;
            else
              outside = true;
          }
        }
        const double expect = outside ? -1.0 : tag(g[0], g[1], g[2]);
        if (f(i, j, k) != expect) ++bad;
      }
  EXPECT_EQ(bad, 0);
}

INSTANTIATE_TEST_SUITE_P(Periodicity, HaloTest,
                         ::testing::Values(std::array<bool, 3>{true, true, true},
                                           std::array<bool, 3>{true, false, true},
                                           std::array<bool, 3>{false, false, false},
                                           std::array<bool, 3>{false, true, false}));

// Stage 0 -> 1 -> 2 puts every global value where the target stage's extents say, and back.
TEST(Transpose, RoundTripMovesGlobalValues) {
  for (const std::array<bool, 3> per :
       {std::array<bool, 3>{true, false, true}, std::array<bool, 3>{false, true, true}}) {
    Decomposition::Options o;
    o.cells = {7, 6, 9};
    o.periodic = per;
    Decomposition d(MPI_COMM_WORLD, o);
    Transpose t01(d, 0), t12(d, 1);
    std::vector<std::vector<double>> buf(3);
    for (int s = 0; s < 3; ++s) buf[std::size_t(s)].assign(d.pencil(s).size(), 0.0);
    auto fill = [&](int s, std::vector<double>& v) {
      const Extent& e = d.pencil(s);
      std::size_t q = 0;
      for (int k = 0; k < e.n[2]; ++k)
        for (int j = 0; j < e.n[1]; ++j)
          for (int i = 0; i < e.n[0]; ++i) v[q++] = tag(e.lo[0] + i, e.lo[1] + j, e.lo[2] + k);
    };
    std::vector<std::vector<double>> want(3);
    for (int s = 0; s < 3; ++s) {
      want[std::size_t(s)].resize(d.pencil(s).size());
      fill(s, want[std::size_t(s)]);
    }
    buf[0] = want[0];
    t01.forward(buf[0].data(), buf[1].data());
    EXPECT_EQ(buf[1], want[1]);
    t12.forward(buf[1].data(), buf[2].data());
    EXPECT_EQ(buf[2], want[2]);
    std::fill(buf[0].begin(), buf[0].end(), 0.0);
    std::fill(buf[1].begin(), buf[1].end(), 0.0);
    t12.backward(buf[2].data(), buf[1].data());
    EXPECT_EQ(buf[1], want[1]);
    t01.backward(buf[1].data(), buf[0].data());
    EXPECT_EQ(buf[0], want[0]);
  }
}

}  // namespace
