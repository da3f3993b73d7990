// Checkpoint/restart and blow-up guard of the fluid driver (issue 3), under mpirun -np 2:
// - a run of 12 steps with a checkpoint at step 6, and a run restarted from that checkpoint on
//   the same 2 ranks, end bitwise identical (memcmp of u, v, w, p);
// - the same restart on 1 rank agrees within round-off (1e-12 of the field scale);
// - a fixed dt 4× above the viscous limit (allowed by the scene) blows up: BlowUpError with
//   the step and the last good checkpoint, which stays readable.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fluid/checkpoint.hpp"
#include "fluid/driver.hpp"
#include "fsi/config.hpp"
#include "fsi/error.hpp"

using namespace fsi::fluid;

namespace {

std::filesystem::path config_dir() { return FSI_FLUID_CONFIG_DIR; }

RunConfig channel(const std::vector<std::string>& extra) {
  std::vector<std::string> ov = {"fluid.bc.y_lo=\"wall\"", "fluid.bc.y_hi=\"wall\"",
                                 "fluid.forcing=\"flow-rate\"", "fluid.fftw=\"estimate\""};
  ov.insert(ov.end(), extra.begin(), extra.end());
  auto s = fsi::config::Scene::load(config_dir() / "fluid_bc_combos.toml", ov);
  s.validate(fluid_program_schema());
  return read_run_config(s);
}

std::filesystem::path scratch(const std::string& name) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  auto p = std::filesystem::temp_directory_path() / ("fsi_fluid_it_" + name + "_" + std::to_string(::getppid()));
  if (rank == 0) {
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return p;
}

bool bitwise_equal(const FluidState& a, const FluidState& b) {
  const Field* fa[4] = {&a.vel.u, &a.vel.v, &a.vel.w, &a.p};
  const Field* fb[4] = {&b.vel.u, &b.vel.v, &b.vel.w, &b.p};
  bool same = a.time == b.time && a.step == b.step;
  for (int q = 0; q < 4; ++q)
    same = same && std::memcmp(fa[q]->data(), fb[q]->data(), fa[q]->size() * sizeof(double)) == 0;
  int s = same ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &s, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return s == 1;
}

}  // namespace

TEST(FluidRestart, BitwiseOnSameRanksRoundOffOnOther) {
  const auto dir = scratch("restart");
  auto cfg = channel({"fluid.steps=12", "checkpoint.every=6", "checkpoint.keep=5"});
  FluidDriver a(cfg, MPI_COMM_WORLD, dir / "a");
  a.run();
  const auto cp6 = checkpoint_path(dir / "a", 6);
  ASSERT_TRUE(std::filesystem::exists(cp6));
  // Outputs of a run: history.csv (header, step 0, 12 steps), final fields + XDMF series.
  int rank0 = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank0);
  if (rank0 == 0) {
    std::ifstream h(dir / "a" / "history.csv");
    std::string line, header;
    std::getline(h, header);
    EXPECT_EQ(header, "step,time,dt,kinetic_energy,max_divergence,flow_rate,pressure_drop,max_du_dt");
    int rows = 0;
    while (std::getline(h, line)) ++rows;
    EXPECT_EQ(rows, 13);
    EXPECT_TRUE(std::filesystem::exists(dir / "a" / "fields" / "fluid_0000000012.h5"));
    EXPECT_TRUE(std::filesystem::exists(dir / "a" / "fluid.xmf"));
  }

  FluidDriver b(cfg, MPI_COMM_WORLD, dir / "b");
  b.run(cp6);
  EXPECT_EQ(b.state().step, 12);
  EXPECT_TRUE(bitwise_equal(a.state(), b.state()));

  // Another rank count: rank 0 alone restarts from the same checkpoint; compare with the
  // 2-rank final checkpoint read on 1 rank.
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm one;
  MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &one);
  double diff = 0.0;
  if (rank == 0) {
    auto c1 = cfg;
    c1.decomposition = {1, 1};
    FluidDriver c(c1, one, {});
    c.run(cp6);
    FluidState ref(c.grid().n_local[0], c.grid().n_local[1], c.grid().n_local[2]);
    read_checkpoint(checkpoint_path(dir / "a", 12), ref, c.grid(), one);
    double scale = 0.0;
    for (int q = 0; q < 4; ++q) {
      const Field& x = q < 3 ? c.state().vel[q] : c.state().p;
      const Field& y = q < 3 ? ref.vel[q] : ref.p;
      for (int k = 1; k <= x.nz(); ++k)
        for (int j = 1; j <= x.ny(); ++j)
          for (int i = 1; i <= x.nx(); ++i) {
            diff = std::max(diff, std::abs(x(i, j, k) - y(i, j, k)));
            scale = std::max(scale, std::abs(y(i, j, k)));
          }
    }
    diff /= scale;
    MPI_Comm_free(&one);
  }
  MPI_Bcast(&diff, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  EXPECT_LT(diff, 1e-12);
}

TEST(FluidBlowUp, StopsWithMessageAndKeepsLastCheckpoint) {
  const auto dir = scratch("blowup");
  // Viscous limit 1.65/12 Δ²/ν with Δ = 1/16, ν = 0.01 is 0.0537 s: take 4×.
  auto cfg = channel({"fluid.steps=400", "fluid.dt=0.2148", "fluid.allow_unstable_dt=true",
                      "checkpoint.every=2", "checkpoint.keep=2", "fluid.diffusion=\"explicit\""});
  FluidDriver d(cfg, MPI_COMM_WORLD, dir);
  std::string message;
  try {
    d.run();
  } catch (const fsi::BlowUpError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "the run did not blow up";
  EXPECT_NE(message.find("blew up at step"), std::string::npos) << message;
  EXPECT_NE(message.find("Last good checkpoint"), std::string::npos) << message;
  const auto last = find_checkpoint(dir);
  FluidState s(d.grid().n_local[0], d.grid().n_local[1], d.grid().n_local[2]);
  read_checkpoint(last, s, d.grid(), d.comm());
  EXPECT_LT(s.step, d.state().step);
  double m = 0;
  for (double x : s.vel.u.span()) m = std::max(m, std::abs(x));
  EXPECT_TRUE(std::isfinite(m));
}

TEST(FluidDt, FixedDtAboveLimitIsRefusedWithReason) {
  auto cfg = channel({"fluid.steps=2", "fluid.dt=0.2148", "fluid.diffusion=\"explicit\""});
  FluidDriver d(cfg, MPI_COMM_WORLD, {});
  try {
    d.prepare();
    FAIL() << "expected a UserError";
  } catch (const fsi::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("viscous stability limit"), std::string::npos) << e.what();
  }
}
