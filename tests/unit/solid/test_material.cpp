// PMB constants and single-bond forces against hand-computed values (DESIGN.md §4).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "fsi/error.hpp"
#include "fsi/solid/bond_kernel.hpp"
#include "fsi/solid/diagnostics.hpp"
#include "fsi/solid/model.hpp"
#include "fsi/solid/stability.hpp"
#include "fsi/solid/surface_correction.hpp"
#include "scene_helpers.hpp"

using namespace fsi::solid;
constexpr double kPi = 3.14159265358979323846;

TEST(SolidPmb, MicromodulusAndCriticalStretch) {
  const double E = 1e9, G0 = 10.0, d = 3e-3, t = 1e-3;
  const auto m3 = PmbMaterial::make(3, false, t, E, G0, 0.0, d, 2500.0);
  EXPECT_DOUBLE_EQ(m3.c, 12.0 * E / (kPi * d * d * d * d));
  EXPECT_NEAR(6.0 * E * d * m3.s0 * m3.s0 / 5.0, G0, 1e-12 * G0);  // G0 = 6Eδ s0²/5
  const auto ps = PmbMaterial::make(2, false, t, E, G0, 0.0, d, 2500.0);
  EXPECT_DOUBLE_EQ(ps.c, 9.0 * E / (kPi * t * d * d * d));
  EXPECT_NEAR(ps.s0, std::sqrt(4.0 * kPi * G0 / (9.0 * E * d)), 1e-15);
  const auto pe = PmbMaterial::make(2, true, t, E, G0, 0.0, d, 2500.0);
  EXPECT_DOUBLE_EQ(pe.c, 48.0 * E / (5.0 * kPi * t * d * d * d));
  EXPECT_NEAR(pe.s0, std::sqrt(5.0 * kPi * G0 / (12.0 * E * d)), 1e-15);
  EXPECT_DOUBLE_EQ(PmbMaterial::make(3, false, t, E, G0, 2e-3, d, 2500.0).s0, 2e-3);
}

TEST(SolidBondKernel, TwoParticleForceAndBreaking) {
  int nranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nranks);
  if (nranks > 1) GTEST_SKIP() << "serial check";
  SolidModel m(test::params_from_text(test::box_scene(2, 1, 1)), MPI_COMM_WORLD);
  ASSERT_EQ(m.n_own, 2);
  const double u = 1e-7;  // stretch 1e-4 below s0 ≈ 1.86e-3
  m.x[1] += u;
  compute_bond_forces(m);
  const double s = u / 1e-3;
  EXPECT_NEAR(m.fx[0], m.material.c * m.volume * s, 1e-9 * m.material.c * m.volume * s);
  EXPECT_DOUBLE_EQ(m.fx[1], -m.fx[0]);
  EXPECT_EQ(m.broken_bonds, 0);
  // Beyond s0 both directed bonds break, and stay broken when the pair comes back.
  m.x[1] = m.X0[1] + 2.0 * m.material.s0 * 1e-3;
  compute_bond_forces(m);
  EXPECT_EQ(m.broken_bonds, 2);
  EXPECT_DOUBLE_EQ(m.damage[0], 1.0);
  EXPECT_NEAR(m.fracture_energy_local, 0.5 * m.material.c * m.material.s0 * m.material.s0 * 1e-3 * m.volume * m.volume,
              1e-12 * m.fracture_energy_local);
  m.x[1] = m.X0[1];
  compute_bond_forces(m);
  EXPECT_EQ(m.fx[0], 0.0);
  EXPECT_EQ(m.broken_bonds, 2);
}

TEST(SolidStableStep, SillingAskariFormulaForTheFullFamily) {
  SolidModel m(test::params_from_text(test::box_scene(7, 7, 7)), MPI_COMM_WORLD);
  double sum = 0.0;
  for (double inv : m.stencil.inv_length) sum += m.material.c * m.volume * inv;
  EXPECT_NEAR(m.dt_silling_askari, std::sqrt(2.0 * m.material.density / sum), 1e-12 * m.dt_silling_askari);
  // DESIGN.md: for m = 3 the limit is about δ √(ρ/(12E)).
  EXPECT_NEAR(m.dt_silling_askari / (3e-3 * std::sqrt(2500.0 / 12e9)), 1.0, 0.05);
  SolidModel sa(test::params_from_text(test::box_scene(7, 7, 7), {"solid.stable_step=\"silling_askari\""}),
                MPI_COMM_WORLD);
  EXPECT_EQ(sa.dt_limit, sa.dt_silling_askari);
  EXPECT_NEAR(sa.dt, 0.8 * sa.dt_limit, 1e-15);
}

TEST(SolidStableStep, PowerIterationLimitIsTheSharpVerletLimit) {
  SolidModel m(test::params_from_text(test::box_scene(7, 7, 7)), MPI_COMM_WORLD);
  // 2/ω_max with 100 iterations against a well converged 2000-iteration estimate (from below:
  // the Rayleigh quotient underestimates ω_max, so the 100-iteration step is at most slightly
  // larger), rounded down to 20 bits.
  const double sharp = linear_stability_dt(m, 2000);
  EXPECT_GE(m.dt_limit, sharp * (1.0 - 1e-5));
  EXPECT_LE(m.dt_limit, sharp * 1.02);
  EXPECT_EQ(m.dt_limit, round_down_20_bits(m.dt_limit));
  EXPECT_NEAR(m.dt, 0.8 * m.dt_limit, 1e-15);
  EXPECT_GT(m.dt_limit / m.dt_silling_askari, 1.5);  // the gain over Silling–Askari
  // A user step between the Silling–Askari bound and the true limit is accepted now, one just
  // above the true limit refused.
  const double between = 0.5 * (m.dt_silling_askari + m.dt_limit);
  auto dt_key = [](double dt) {
    std::ostringstream o;
    o.precision(17);
    o << "solid.dt=" << dt;
    return o.str();
  };
  EXPECT_NO_THROW(SolidModel(test::params_from_text(test::box_scene(7, 7, 7), {dt_key(between)}),
                             MPI_COMM_WORLD));
  EXPECT_THROW(SolidModel(test::params_from_text(test::box_scene(7, 7, 7),
                                                 {dt_key(1.01 * m.dt_limit)}),
                          MPI_COMM_WORLD),
               fsi::UserError);
}

TEST(SolidStableStep, UserStepAboveTheLimitIsRefused) {
  EXPECT_THROW(SolidModel(test::params_from_text(test::box_scene(4, 4, 4), {"solid.dt=1e-5"}), MPI_COMM_WORLD),
               fsi::UserError);
  EXPECT_NO_THROW(SolidModel(test::params_from_text(test::box_scene(4, 4, 4), {"solid.dt=1e-5",
                                                                                 "solid.allow_unstable_dt=true"}),
                             MPI_COMM_WORLD));
}

TEST(SolidSurfaceCorrection, BulkFactorOneAndSurfaceStiffened) {
  SolidModel m(test::params_from_text(test::box_scene(9, 9, 9), {"solid.surface_correction=true"}), MPI_COMM_WORLD);
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    const auto& n = m.lattice.index[std::size_t(m.gid[i])];
    const bool interior = n[0] >= 3 && n[0] <= 5 && n[1] >= 3 && n[1] <= 5 && n[2] >= 3 && n[2] <= 5;
    for (auto b = std::size_t(m.bonds.row[i]); b < std::size_t(m.bonds.row[i + 1]); ++b) {
      const auto j = std::size_t(m.gid[std::size_t(m.bonds.nbr[b])]);
      const auto& nj = m.lattice.index[j];
      const bool interior_j = nj[0] >= 3 && nj[0] <= 5 && nj[1] >= 3 && nj[1] <= 5 && nj[2] >= 3 && nj[2] <= 5;
      if (interior && interior_j) {
        EXPECT_FLOAT_EQ(m.bonds.w[b], 1.0f);
      }
      if (n[0] == 0 && nj[0] == 0) {
        EXPECT_GT(m.bonds.w[b], 1.0f);  // face particles are stiffened
      }
    }
  }
}

TEST(SolidStress, UniformStretchGivesTheLatticeSumStress) {
  // Interior particle of a uniformly stretched block (x -> (1+ε) x): σ_xx = ½ c ε V Σ ξ_x² n_x² /|ξ|
  // over the family (the lattice sum); check the diagnostic against it.
  SolidModel m(test::params_from_text(test::box_scene(9, 9, 9)), MPI_COMM_WORLD);
  const double eps = 1e-5;
  for (std::size_t i = 0; i < std::size_t(m.n_local); ++i) m.x[i] = m.X0[i] * (1.0 + eps);
  std::vector<double> sigma, smax;
  particle_stress(m, sigma, smax);
  double expect = 0.0;
  for (std::size_t o = 0; o < m.stencil.size(); ++o) {
    const double L = m.stencil.length[o], dx = m.stencil.offset[o][0] * 1e-3;
    const double s = std::sqrt(std::pow(dx * (1 + eps), 2) + L * L - dx * dx) / L - 1.0;
    expect += 0.5 * m.material.c * s * m.volume * std::pow(dx * (1 + eps), 2) / (L * (1.0 + s));
  }
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    const auto& n = m.lattice.index[std::size_t(m.gid[i])];
    if (n[0] == 4 && n[1] == 4 && n[2] == 4) {
      EXPECT_NEAR(sigma[9 * i], expect, 1e-9 * expect);
      EXPECT_NEAR(smax[i], expect, 1e-6 * expect);
    }
  }
}
