// Integrator, guard, checkpoint, contact and decomposition against exact expectations.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "fsi/error.hpp"
#include "fsi/solid/checkpoint.hpp"
#include "fsi/solid/contact.hpp"
#include "fsi/solid/diagnostics.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/solid/model.hpp"
#include "scene_helpers.hpp"

using namespace fsi::solid;

namespace {
// A smooth velocity field that stretches bonds past s0 near the middle after some steps.
void kick(SolidModel& m, double amplitude) {
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    const double xr = m.X0[i] / 1e-2;
    m.vx[i] = amplitude * std::sin(3.0 * xr) * (m.motion[i] == Motion::Free);
    m.vy[i] = 0.3 * amplitude * std::cos(2.0 * xr);
  }
}
}  // namespace

TEST(SolidVerlet, AdvanceEndsExactlyOnTheWindow) {
  SolidModel m(test::params_from_text(test::box_scene(5, 5, 5)), MPI_COMM_WORLD);
  VelocityVerlet verlet(m);
  const double window = 3.3 * m.dt;
  EXPECT_EQ(verlet.advance(window), 4);
  EXPECT_EQ(m.time, window);
  EXPECT_EQ(verlet.advance(window + 2.0 * m.dt), 2);
}

TEST(SolidVerlet, BlowUpIsCaughtWithAClearMessage) {
  SolidModel m(test::params_from_text(test::box_scene(6, 6, 6), {"solid.dt_safety=5.0", "solid.allow_unstable_dt=true", "solid.breaking=false"}),
               MPI_COMM_WORLD);
  kick(m, 1e-3);
  VelocityVerlet verlet(m);
  try {
    verlet.advance(400 * m.dt);
    FAIL() << "no blow-up at 5x the Silling–Askari step (about 2.4x the sharp limit)";
  } catch (const fsi::BlowUpError& e) {
    EXPECT_NE(std::string(e.what()).find("blew up"), std::string::npos);
  }
}

TEST(SolidCheckpoint, RestartIsBitwiseIdentical) {
  const auto text = test::box_scene(8, 5, 5);
  const std::vector<std::string> set = {"solid.contact=true", "solid.fracture_energy=0.05"};
  SolidModel a(test::params_from_text(text, set), MPI_COMM_WORLD);
  kick(a, 2.0);
  VelocityVerlet va(a);
  va.advance(20 * a.dt);
  const std::filesystem::path file = "solid_unit_checkpoint.bin";
  write_checkpoint(a, file);
  va.advance(a.time + 30 * a.dt);
  ASSERT_GT(a.global_broken_bonds(), 0) << "the test should exercise breaking";

  SolidModel b(test::params_from_text(text, set), MPI_COMM_WORLD);
  read_checkpoint(b, file);
  VelocityVerlet vb(b);
  vb.advance(a.time);
  EXPECT_EQ(b.step, a.step);
  EXPECT_EQ(b.global_broken_bonds(), a.global_broken_bonds());
  for (std::size_t i = 0; i < std::size_t(a.n_own); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]);
    ASSERT_EQ(a.vy[i], b.vy[i]);
    ASSERT_EQ(a.damage[i], b.damage[i]);
  }
}

// Two 4 mm contact blocks 4 mm apart along x (a gap larger than δ = 3Δ: no bond between them).
const char* const kTwoSeparateBlocks =
    "[solid]\nspacing = 1e-3\ncontact = true\n"
    "[[solid.shape]]\nkind = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.004, 0.004, 0.004]\n"
    "[[solid.shape]]\nkind = \"box\"\nmin = [0.008, 0.0, 0.0]\nmax = [0.012, 0.004, 0.004]\n"
    "[[solid.shape]]\nkind = \"box\"\nop = \"subtract\"\nmin = [0.004, 0.0, 0.0]\nmax = [0.008, 0.004, 0.004]\n";

TEST(SolidContact, SeparateBlocksRepelWithoutBonds) {
  // Two blocks 2 spacings apart (farther than δ? no: bonded pairs are only inside each block
  // because the gap is larger than δ = 3Δ); move them together and check the repulsion.
  const std::string text = kTwoSeparateBlocks;
  SolidModel m(test::params_from_text(text), MPI_COMM_WORLD);
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    m.vx[i] = m.X0[i] < 0.006 ? 5.0 : -5.0;
  VelocityVerlet v(m);
  const auto e0 = energies(m);
  double min_gap = 1.0;
  for (int k = 0; k < 3000; ++k) {
    v.step(m.dt);
    double lo = 1.0, hi = -1.0;
    for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
      if (m.X0[i] < 0.006) hi = std::max(hi, m.x[i]);
      else lo = std::min(lo, m.x[i]);
    }
    double g[2] = {-hi, lo}, gg[2];
    MPI_Allreduce(g, gg, 2, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    min_gap = std::min(min_gap, gg[1] + gg[0]);
  }
  // They met (initial gap 5 mm between the facing layers), did not interpenetrate, and bounced.
  EXPECT_GT(min_gap, 0.3e-3);
  EXPECT_LT(min_gap, 1.35e-3);
  double p = 0.0, pg = 0.0;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) p += (m.X0[i] < 0.006 ? 1.0 : 0.0) * m.vx[i];
  MPI_Allreduce(&p, &pg, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_LT(pg, 0.0) << "the left block should move back to the left";
  const auto e1 = energies(m);
  EXPECT_NEAR(e1.total(), e0.total(), 0.05 * e0.total());  // contact is conservative
  EXPECT_GT(m.contact.builds, 1);
}

TEST(SolidContact, ErodedMaterialTouchesNothingOnAnyRank) {
  // The two blocks of SeparateBlocksRepelWithoutBonds; after the first step (the contact list is
  // built) the right block is removed as eroded material. The left block then flies through
  // where it stood: its momentum stays that of the kick (no contact force), and on several
  // ranks, where the right block's particles are ghosts of the left block's owners, the run is
  // the one-rank run bit for bit (an eroded ghost that still pushed would break both).
  const std::string text = kTwoSeparateBlocks;
  SolidModel par(test::params_from_text(text), MPI_COMM_WORLD);
  SolidModel ser(test::params_from_text(text), MPI_COMM_SELF);
  double p0 = 0.0;
  for (SolidModel* m : {&par, &ser}) {
    for (std::size_t i = 0; i < std::size_t(m->n_own); ++i) m->vx[i] = m->X0[i] < 0.006 ? 10.0 : 0.0;
  }
  for (std::size_t i = 0; i < std::size_t(ser.n_own); ++i) p0 += ser.vx[i];
  VelocityVerlet vp(par), vs(ser);
  vp.step(par.dt);
  vs.step(ser.dt);
  for (SolidModel* m : {&par, &ser})
    for (std::size_t i = 0; i < std::size_t(m->n_own); ++i)
      if (m->X0[i] > 0.006) m->motion[i] = Motion::Eroded;
  const int builds = int(ser.contact.builds);
  const int steps = int(std::ceil(6e-3 / (10.0 * ser.dt)));  // 6 mm at 10 m/s
  for (int k = 0; k < steps; ++k) {
    vp.step(par.dt);
    vs.step(ser.dt);
  }
  EXPECT_GT(ser.contact.builds, builds);  // the removal rebuilt the list
  double p1 = 0.0, lead = -1.0;
  for (std::size_t i = 0; i < std::size_t(ser.n_own); ++i)
    if (ser.X0[i] < 0.006) {
      p1 += ser.vx[i];
      lead = std::max(lead, ser.x[i]);
    }
  EXPECT_NEAR(p1, p0, 1e-9 * p0);  // bonds are internal: the left block's momentum is unchanged
  EXPECT_GT(lead, 0.009);          // it passed the right block's first layer (x = 8.5 mm)
  for (std::size_t i = 0; i < std::size_t(par.n_own); ++i) {
    const auto g = std::size_t(par.gid[i]);
    ASSERT_EQ(par.x[i], ser.x[g]);
    ASSERT_EQ(par.vx[i], ser.vx[g]);
  }
}

TEST(SolidDecomposition, SameResultAsOneRank) {
  int nranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nranks);
  const auto text = test::box_scene(10, 6, 5);
  const std::vector<std::string> set = {"solid.contact=true", "solid.fracture_energy=0.05"};
  SolidModel par(test::params_from_text(text, set), MPI_COMM_WORLD);
  SolidModel ser(test::params_from_text(text, set), MPI_COMM_SELF);
  kick(par, 2.0);
  kick(ser, 2.0);
  VelocityVerlet vp(par), vs(ser);
  vp.advance(60 * par.dt);
  vs.advance(60 * ser.dt);
  EXPECT_GT(ser.broken_bonds, 0);
  EXPECT_EQ(par.global_broken_bonds(), ser.broken_bonds);
  for (std::size_t i = 0; i < std::size_t(par.n_own); ++i) {
    const auto g = std::size_t(par.gid[i]);
    ASSERT_EQ(par.x[i], ser.x[g]);
    ASSERT_EQ(par.z[i], ser.z[g]);
    ASSERT_EQ(par.damage[i], ser.damage[g]);
  }
  (void)nranks;
}
