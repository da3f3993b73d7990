// Surface markers: counts and vector areas of a cube, before and after a crack.
#include <gtest/gtest.h>

#include <cmath>

#include "fsi/solid/bond_kernel.hpp"
#include "fsi/solid/markers.hpp"
#include "fsi/solid/model.hpp"
#include "scene_helpers.hpp"

using namespace fsi::solid;

namespace {
struct Sums {
  double count = 0, ax = 0, abs_ax = 0, ay = 0, az = 0;
};
Sums sums(const SurfaceMarkers& mk) {
  Sums s;
  s.count = double(mk.size());
  for (std::size_t k = 0; k < mk.size(); ++k) {
    s.ax += mk.area[k] * mk.nx[k];
    s.abs_ax += mk.area[k] * std::fabs(mk.nx[k]);
    s.ay += mk.area[k] * mk.ny[k];
    s.az += mk.area[k] * mk.nz[k];
  }
  double in[5] = {s.count, s.ax, s.abs_ax, s.ay, s.az}, out[5];
  MPI_Allreduce(in, out, 5, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return {out[0], out[1], out[2], out[3], out[4]};
}
}  // namespace

TEST(SolidMarkers, CubeSurfaceAndCrackFaces) {
  SolidModel m(test::params_from_text(test::box_scene(5, 5, 5)), MPI_COMM_WORLD);
  SurfaceMarkers mk;
  EXPECT_TRUE(update_markers(m, mk));
  const double A = 1e-6;  // Δ² (m²)
  Sums s = sums(mk);
  EXPECT_EQ(s.count, 125.0 - 27.0);
  EXPECT_NEAR(s.ax, 0.0, 1e-18);  // closed surface: Σ A n = 0
  EXPECT_NEAR(s.ay, 0.0, 1e-18);
  EXPECT_NEAR(s.abs_ax, 2.0 * 25.0 * A, 1e-15);  // projected area of the two x faces
  EXPECT_FALSE(update_markers(m, mk));           // nothing broke: same set
  // Crack at the mid-plane between layers 2 and 3: both crack faces become surfaces.
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    if (m.lattice.index[std::size_t(m.gid[i])][0] >= 3) m.x[i] += 1e-3;
  m.exchange_positions();
  compute_bond_forces(m);
  EXPECT_TRUE(update_markers(m, mk));
  s = sums(mk);
  EXPECT_EQ(s.count, 125.0 - 27.0 + 18.0);
  EXPECT_NEAR(s.abs_ax, 4.0 * 25.0 * A, 1e-15);
  EXPECT_NEAR(s.ax, 0.0, 1e-18);
}

TEST(SolidMarkers, ClampedParticlesAreNotMarkers) {
  const std::string text = test::box_scene(4, 4, 4) +
                           "[[solid.region]]\nname = \"base\"\ntype = \"clamp\"\nmin = [0.0, 0.0, 0.0]\n"
                           "max = [0.004, 0.001, 0.004]\n";
  SolidModel m(test::params_from_text(text), MPI_COMM_WORLD);
  SurfaceMarkers mk;
  update_markers(m, mk);
  for (std::size_t k = 0; k < mk.size(); ++k) EXPECT_GT(mk.y[k], 1e-3);
  // 56 surface particles minus the 16 clamped ones; layer 1 stays covered by the clamp.
  EXPECT_EQ(sums(mk).count, 56.0 - 16.0);
}
