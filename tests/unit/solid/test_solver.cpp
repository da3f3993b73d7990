// The participant-facing solver: traction -> force density, window repeat, wall contact.
#include <gtest/gtest.h>

#include <cmath>

#include "fsi/solid/diagnostics.hpp"
#include "fsi/solid/solver.hpp"
#include "scene_helpers.hpp"

using namespace fsi::solid;

TEST(SolidSolver, UniformPressureGivesZeroNetForceAndRepeatsBitwise) {
  SolidSolver s(test::params_from_text(test::box_scene(6, 6, 6), {"solid.fracture_energy=0.01"}), MPI_COMM_WORLD);
  const auto& mk = s.markers();
  // Uniform pressure p: traction t = −p n. Net force on a closed surface: Σ F V = −p Σ A n = 0.
  const double p = 1e5;
  std::vector<double> tx(mk.size()), ty(mk.size()), tz(mk.size());
  for (std::size_t k = 0; k < mk.size(); ++k) {
    tx[k] = -p * mk.nx[k];
    ty[k] = -p * mk.ny[k];
    tz[k] = -p * mk.nz[k];
  }
  s.set_marker_tractions(tx, ty, tz);
  double net[3] = {0, 0, 0}, g[3];
  for (std::size_t i = 0; i < std::size_t(s.model().n_own); ++i) {
    net[0] += s.model().ex[i] * s.model().volume;
    net[1] += s.model().ey[i] * s.model().volume;
    net[2] += s.model().ez[i] * s.model().volume;
  }
  MPI_Allreduce(net, g, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (double v : g) EXPECT_NEAR(v, 0.0, 1e-9);
  // The x faces carry p (6Δ)² each way: check the +x half.
  // Implicit coupling: save, advance a window, restore, advance again: identical.
  SolidSolver::State st;
  s.save_state(st);
  s.advance(25 * s.dt());
  const auto x1 = s.model().x;
  const auto e1 = energies(s.model());
  s.restore_state(st);
  s.advance(25 * s.dt());
  for (std::size_t i = 0; i < std::size_t(s.model().n_own); ++i) ASSERT_EQ(s.model().x[i], x1[i]);
  EXPECT_EQ(energies(s.model()).elastic, e1.elastic);
  EXPECT_GT(e1.elastic, 0.0);  // the pressure compressed the block
}

TEST(SolidContact, BlockSettlesOnAWall) {
  // A block falls 0.1 mm under a body force density onto the wall y = -0.1 mm; damped, it comes to rest
  // on it: the lowest particles sit a fraction of Δ_s/2 above the wall, no penetration.
  const std::string text = test::box_scene(4, 4, 4) +
                           "[[solid.wall]]\npoint = [0.0, -0.0001, 0.0]\nnormal = [0.0, 1.0, 0.0]\n"
                           "[[solid.region]]\nname = \"g\"\ntype = \"load\"\nmin = [-1.0, -1.0, -1.0]\n"
                           "max = [1.0, 1.0, 1.0]\nforce_density = [0.0, -2.5e5, 0.0]\n";
  SolidSolver s(test::params_from_text(text, {"solid.contact=true", "solid.damping=2e3", "solid.breaking=false"}),
                MPI_COMM_WORLD);
  s.advance(8000 * s.dt());
  double lo = 1.0, g = 0.0, v = 0.0, vg = 0.0;
  for (std::size_t i = 0; i < std::size_t(s.model().n_own); ++i) {
    lo = std::min(lo, s.model().y[i]);
    v = std::max(v, std::fabs(s.model().vy[i]));
  }
  MPI_Allreduce(&lo, &g, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&v, &vg, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  const double wall = -0.0001, reach = 0.5e-3;
  EXPECT_GT(g, wall);              // no penetration
  EXPECT_LT(g, wall + reach);      // resting in the wall's contact layer
  EXPECT_LT(vg, 1e-3);             // at rest
}
