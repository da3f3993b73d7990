// Quasi-static integrator (issue 8): velocities from the window's displacement, exact
// save/restore for repeated implicit windows, bitwise checkpoint restarts, skipped solves.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fsi/error.hpp"
#include "fsi/solid/checkpoint.hpp"
#include "fsi/solid/quasi_static.hpp"
#include "fsi/solid/solver.hpp"
#include "scene_helpers.hpp"

using namespace fsi::solid;

namespace {
// A 10 x 4 x 4 bar clamped over its first 3 layers, quasi-static.
std::string clamped_bar() {
  return test::box_scene(10, 4, 4) +

         "[[solid.region]]\nname = \"clamp\"\ntype = \"clamp\"\nkind = \"box\"\nmin = [-0.001, -0.001, -0.001]\n"
         "max = [0.003, 0.005, 0.005]\n";
}
std::vector<std::string> qs_settings(std::vector<std::string> more = {}) {
  more.push_back("solid.dynamics=\"quasi-static\"");
  more.push_back("solid.quasi_static.tolerance=1e-9");
  return more;
}
// Body force densities (N/m^3) pulling the free end in x and bending it in y, plus, for
// scale > 0.6, a point load on the far corner particle that tears it off (its bonds break, it
// is cut free and eroded) while the rest of the bar holds.
void load(QuasiStatic& qs, const SolidModel& m, double scale) {
  std::vector<double> fx(std::size_t(m.n_own)), fy(fx.size()), fz(fx.size(), 0.0);
  for (std::size_t i = 0; i < fx.size(); ++i) {
    const double s = m.X0[i] > 0.0085 ? scale : 0.0;
    fx[i] = 4e7 * s;
    fy[i] = 1e7 * s;
    if (m.X0[i] > 0.009 && m.Y0[i] > 0.003 && m.Z0[i] > 0.003) fx[i] += 4e10 * std::max(0.0, scale - 0.6);
  }
  qs.set_external_force(fx, fy, fz);
}
}  // namespace

TEST(SolidQuasiStatic, ReachesEquilibriumAndVelocityIsDisplacementOverWindow) {
  SolidModel m(test::params_from_text(clamped_bar(), qs_settings({"solid.breaking=false"})), MPI_COMM_WORLD);
  QuasiStatic qs(m);
  load(qs, m, 1.0);
  const auto x0 = m.x;
  EXPECT_EQ(qs.advance(2e-3), 1);
  EXPECT_LE(qs.stats().residual_last, 1e-9);
  double vmax = 0.0;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    EXPECT_DOUBLE_EQ(m.vx[i], (m.x[i] - x0[i]) / 2e-3);
    if (m.motion[i] == Motion::Clamped) {
      EXPECT_EQ(m.x[i], x0[i]);
    }
    vmax = std::max(vmax, std::fabs(m.vx[i]));
  }
  EXPECT_GT(vmax, 0.0);
  // The same load again: skipped, at rest.
  EXPECT_EQ(qs.advance(4e-3), 0);
  EXPECT_EQ(qs.stats().skipped, 1);
  for (double v : m.vx) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(m.time, 4e-3);
}

TEST(SolidQuasiStatic, FreeBodyIsRefused) {
  SolidModel m(test::params_from_text(test::box_scene(4, 4, 4), qs_settings()), MPI_COMM_WORLD);
  EXPECT_THROW(QuasiStatic qs(m), fsi::UserError);
}

TEST(SolidQuasiStatic, SaveRestoreRepeatsAWindowBitwiseWithBreaking) {
  SolidSolver s(test::params_from_text(clamped_bar(), qs_settings({"solid.critical_stretch=1.2e-3"})), MPI_COMM_WORLD);
  auto& qs = dynamic_cast<QuasiStatic&>(s.integrator());
  load(qs, s.model(), 0.5);
  s.advance(1e-3);
  SolidSolver::State st;
  s.save_state(st);
  load(qs, s.model(), 1.0);
  s.advance(2e-3);
  ASSERT_GT(s.model().global_broken_bonds(), 0) << "the test should exercise breaking";
  ASSERT_GT(s.model().global_eroded_particles(), 0) << "and erosion";
  const auto x1 = s.model().x;
  const auto v1 = s.model().vy;
  const auto broken = s.model().global_broken_bonds();
  const auto eroded = s.model().global_eroded_particles();
  s.restore_state(st);
  load(qs, s.model(), 1.0);
  s.advance(2e-3);
  EXPECT_EQ(s.model().global_broken_bonds(), broken);
  EXPECT_EQ(s.model().global_eroded_particles(), eroded);
  for (std::size_t i = 0; i < std::size_t(s.model().n_own); ++i) {
    ASSERT_EQ(s.model().x[i], x1[i]);
    ASSERT_EQ(s.model().vy[i], v1[i]);
  }
}

TEST(SolidQuasiStatic, CheckpointRestartIsBitwise) {
  const auto text = clamped_bar();
  const auto set = qs_settings({"solid.critical_stretch=1.2e-3"});
  SolidModel a(test::params_from_text(text, set), MPI_COMM_WORLD);
  QuasiStatic qa(a);
  load(qa, a, 0.5);
  qa.advance(1e-3);
  const std::filesystem::path file = "solid_unit_qs_checkpoint.bin";
  write_checkpoint(a, file);
  qa.advance(2e-3);  // unchanged load: skipped on both
  EXPECT_EQ(a.global_broken_bonds(), 0);
  load(qa, a, 1.0);
  qa.advance(3e-3);
  ASSERT_GT(a.global_broken_bonds(), 0);

  SolidModel b(test::params_from_text(text, set), MPI_COMM_WORLD);
  read_checkpoint(b, file);
  QuasiStatic qb(b);
  load(qb, b, 0.5);
  qb.advance(2e-3);
  EXPECT_EQ(qb.stats().skipped, 1);
  load(qb, b, 1.0);
  qb.advance(3e-3);
  EXPECT_EQ(b.step, a.step);
  EXPECT_EQ(b.global_broken_bonds(), a.global_broken_bonds());
  for (std::size_t i = 0; i < std::size_t(a.n_own); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]);
    ASSERT_EQ(a.vx[i], b.vx[i]);
    ASSERT_EQ(a.motion[i], b.motion[i]);
  }
}

// A checkpoint of a run that did not remove what this scene removes at the start (a dynamic-only
// run, restarted into a scene with a quasi-static phase) is refused, naming solid.dynamics.
TEST(SolidQuasiStatic, CheckpointWithoutTheStartRemovalIsRefused) {
  const auto text = clamped_bar();
  SolidModel a(test::params_from_text(text, qs_settings({})), MPI_COMM_WORLD);
  const std::filesystem::path file = "solid_unit_qs_removal_checkpoint.bin";
  write_checkpoint(a, file);  // nothing removed
  SolidModel b(test::params_from_text(text, qs_settings({})), MPI_COMM_WORLD);
  if (b.rank == 0) b.motion[0] = Motion::Eroded;  // removed at the start of this run (one particle)
  try {
    read_checkpoint(b, file);
    FAIL() << "the checkpoint was accepted";
  } catch (const fsi::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("solid.dynamics"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 particles"), std::string::npos) << e.what();
  }
  SolidModel c(test::params_from_text(text, qs_settings({})), MPI_COMM_WORLD);
  EXPECT_NO_THROW(read_checkpoint(c, file)) << "the same start: accepted";
}

// fragments = "dynamic": block B of solid_qs_fragments.toml, joined to the clamped block A by a
// 2 x 2 neck and pulled off, is stepped, not eroded; a repeated window after a restore and a checkpoint restart
// reproduce it bit for bit.
TEST(SolidQuasiStatic, DynamicFragmentsMoveAndRepeatBitwise) {
  std::ifstream in(FSI_QS_FRAGMENTS_SCENE);  // configs/verification/solid_qs_fragments.toml
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  const auto set = qs_settings({"solid.quasi_static.fragments=dynamic"});
  SolidSolver s(test::params_from_text(text, set), MPI_COMM_WORLD);
  auto& qs = dynamic_cast<QuasiStatic&>(s.integrator());
  SolidModel& m = s.model();
  s.advance(1e-4);
  ASSERT_GE(m.global_fragment_particles(), 216) << "block B (6 x 6 x 6) should be cut free";
  EXPECT_EQ(m.global_eroded_particles(), 0);
  EXPECT_EQ(qs.stats().fragment_particles, m.global_fragment_particles());
  const std::filesystem::path file = "solid_unit_qs_fragment_checkpoint.bin";
  write_checkpoint(m, file);
  SolidSolver::State st;
  s.save_state(st);
  const auto x0 = m.x;
  s.advance(1.1e-4);
  EXPECT_GT(qs.stats().fragment_steps_last, 0);
  EXPECT_EQ(qs.stats().skipped, 1) << "the body's load is unchanged: its solve is skipped, the fragment stepped";
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    if (m.motion[i] == Motion::Fragment && m.X0[i] > 0.009) {
      EXPECT_GT(m.x[i] - x0[i], 0.0);  // pulled in +x
    }
    if (m.motion[i] == Motion::Free) {
      EXPECT_EQ(m.x[i], x0[i]);
    }
  }
  const auto x1 = m.x;
  const auto v1 = m.vx;
  s.restore_state(st);
  s.advance(1.1e-4);
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    ASSERT_EQ(m.x[i], x1[i]);
    ASSERT_EQ(m.vx[i], v1[i]);
  }
  SolidModel b(test::params_from_text(text, set), MPI_COMM_WORLD);
  read_checkpoint(b, file);
  QuasiStatic qb(b);
  qb.advance(1.1e-4);
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    ASSERT_EQ(b.x[i], x1[i]);
    ASSERT_EQ(b.vx[i], v1[i]);
    ASSERT_EQ(b.motion[i], m.motion[i]);
  }
}

TEST(SolidSolverAdvance, MaxDtCapsOneCallAndKeepsTheOwnStep) {
  SolidSolver s(test::params_from_text(test::box_scene(5, 5, 5)), MPI_COMM_WORLD);
  const double own = s.dt();
  EXPECT_EQ(s.advance(4.0 * own, 0.5 * own), 8);  // capped: 8 steps of own/2
  EXPECT_EQ(s.dt(), own);
  EXPECT_EQ(s.advance(8.0 * own, 0.0), 4);  // uncapped
}
