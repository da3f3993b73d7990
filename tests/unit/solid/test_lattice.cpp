// Lattice, stencil and bond storage: counts against hand-counted lattice sums.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "fsi/solid/lattice.hpp"
#include "fsi/solid/model.hpp"
#include "scene_helpers.hpp"

using namespace fsi::solid;

TEST(SolidStencil, CountsIntegerPointsInsideTheHorizon) {
  // Integer points with 0 < |n| <= 3: 122 in 3D (the m = 3 family), 28 in 2D; neighbours at
  // exactly 3Δ ((3,0,0) and permutations) are included.
  EXPECT_EQ(make_stencil(1e-3, 3.0, 3, false).size(), 122u);
  EXPECT_EQ(make_stencil(1e-3, 3.0, 2, false).size(), 28u);
  EXPECT_EQ(make_stencil(1e-3, 1.0, 3, false).size(), 6u);
  EXPECT_EQ(make_stencil(1e-3, 2.0, 3, false).size(), 32u);  // 6 + 12 + 8 + 6
  const auto s = make_stencil(1e-3, 3.0, 3, false);
  EXPECT_NE(std::find(s.offset.begin(), s.offset.end(), std::array<int, 3>{3, 0, 0}), s.offset.end());
  // Partial volumes: bonds out to 3.5Δ, weight 1 inside 2.5Δ, (3.5 − r) between.
  const auto pv = make_stencil(1e-3, 3.0, 3, true);
  EXPECT_GT(pv.size(), 122u);
  for (std::size_t o = 0; o < pv.size(); ++o) {
    const double r = pv.length[o] / 1e-3;
    EXPECT_NEAR(pv.weight[o], std::clamp(3.5 - r, 0.0, 1.0), 1e-12);
  }
}

TEST(SolidLattice, BoxSphereDifferenceAndMortonOrder) {
  Geometry g;
  Shape box;
  box.min = {0, 0, 0};
  box.max = {0.01, 0.01, 0.01};
  g.ops.push_back({box, false});
  const Lattice a = make_lattice(g, 1e-3, 3, true);
  EXPECT_EQ(a.size(), 1000u);
  EXPECT_NEAR(a.x[0], 0.5e-3, 1e-15);
  // Morton order: the first 8 particles are the first 2x2x2 octant.
  for (int p = 0; p < 8; ++p)
    for (int d = 0; d < 3; ++d) EXPECT_LT(a.index[std::size_t(p)][d], 2);
  Shape hole;
  hole.kind = Shape::Kind::Sphere;
  hole.center = {0.005, 0.005, 0.005};
  hole.radius = 0.0021;  // contains the 4^3 - 8 ... lattice points within 2.1 mm
  g.ops.push_back({hole, true});
  const Lattice b = make_lattice(g, 1e-3, 3, false);
  std::size_t inside = 0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    const double dx = a.x[p] - 0.005, dy = a.y[p] - 0.005, dz = a.z[p] - 0.005;
    inside += dx * dx + dy * dy + dz * dz <= 0.0021 * 0.0021;
  }
  EXPECT_GT(inside, 0u);
  EXPECT_EQ(b.size(), 1000u - inside);
}

TEST(SolidBonds, SymmetricSortedAndCompact) {
  SolidModel m(test::params_from_text(test::box_scene(9, 8, 7)), MPI_COMM_WORLD);
  std::int64_t local = std::int64_t(m.bonds.size()), total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  // Directed bond count = Σ over offsets of the number of particle pairs at that offset.
  std::int64_t expect = 0;
  for (const auto& d : m.stencil.offset)
    expect += std::int64_t(std::max(0, 9 - std::abs(d[0]))) * std::max(0, 8 - std::abs(d[1])) *
              std::max(0, 7 - std::abs(d[2]));
  EXPECT_EQ(total, expect);
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    for (auto b = std::size_t(m.bonds.row[i]) + 1; b < std::size_t(m.bonds.row[i + 1]); ++b)
      EXPECT_LT(m.gid[std::size_t(m.bonds.nbr[b - 1])], m.gid[std::size_t(m.bonds.nbr[b])]);
  EXPECT_LE(m.bonds.bytes_per_bond(), 16.0);
  // An interior particle has the full family of 122.
  bool found = false;
  for (std::size_t i = 0; i < std::size_t(m.n_own) && !found; ++i) {
    const auto& n = m.lattice.index[std::size_t(m.gid[i])];
    if (n[0] >= 3 && n[0] <= 5 && n[1] >= 3 && n[1] <= 4 && n[2] == 3) {
      EXPECT_EQ(m.bonds.row[i + 1] - m.bonds.row[i], 122);
      found = true;
    }
  }
}

TEST(SolidLattice, CylinderAndUnion) {
  // Cylinder of radius 2.5 mm along z through (5, 5) mm, 4 mm long, on a 1 mm lattice: the
  // cell centres within 2.5 mm of the axis in one layer (hand count: 21), times 4 layers.
  Geometry g;
  Shape cyl;
  cyl.kind = Shape::Kind::Cylinder;
  cyl.p0 = {0.005, 0.005, 0.0};
  cyl.p1 = {0.005, 0.005, 0.004};
  cyl.radius = 0.0025;
  g.ops.push_back({cyl, false});
  const Lattice a = make_lattice(g, 1e-3, 3, true);
  // Cell centres at 3..7 mm in x and y: offsets (−2..2)² mm from the axis, minus the 4 corners.
  const std::size_t layer = 21;
  EXPECT_EQ(a.size(), 4 * layer);
  // Union with a disjoint box adds its 2 x 2 x 4 particles.
  Shape box;
  box.min = {0.0199, 0.0025, 0.0};  // centres x 20, 21 and y 3, 4 mm (lattice aligned to the union box)
  box.max = {0.0219, 0.0045, 0.004};
  g.ops.push_back({box, false});
  EXPECT_EQ(make_lattice(g, 1e-3, 3, true).size(), a.size() + 16u);
}
