// fsi-fluid's reading of a scene (issue 9): a 2D case with nz = 1 takes length = [Lx, Ly] and
// sets Lz = Δ; three lengths that do not match say how to write a 2D case; the divergence
// guard's velocity scale is a moving wall's speed when nothing else sets it; the steady-state
// stop ends a run of a flow that no longer changes (a Taylor–Green vortex does, so it does not).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fluid/driver.hpp"
#include "fluid/run_config.hpp"
#include "fsi/config.hpp"
#include "fsi/error.hpp"

using namespace fsi::fluid;

namespace {
RunConfig read(const std::string& text, const std::vector<std::string>& overrides = {}) {
  auto scene = fsi::config::Scene::parse(text, "test.toml", overrides);
  scene.validate(fluid_program_schema());
  return read_run_config(scene);
}

const std::string kCavity = R"(
[run]
end_time = 1.0
[fluid]
grid = [8, 4, 1]
length = [2.0, 1.0]
nu = 0.01
[fluid.bc]
x_lo = "wall"
x_hi = "wall"
y_lo = "wall"
y_hi = "wall"
y_hi_velocity = [10.0, 0.0, 0.0]
)";
}  // namespace

TEST(FluidRunConfig, TwoDimensionalLengthSetsOneCellDepth) {
  const RunConfig c = read(kCavity);
  EXPECT_EQ(c.cells[2], 1);
  EXPECT_DOUBLE_EQ(c.length[2], 0.25);
  EXPECT_DOUBLE_EQ(c.length[0], 2.0);
}

TEST(FluidRunConfig, MismatchedDepthOfA2DCaseSaysHowToWriteIt) {
  try {
    read(kCavity, {"fluid.length=[2.0, 1.0, 1.0]"});
    FAIL() << "accepted Lz = 1 with nz = 1 and Δ = 0.25";
  } catch (const fsi::UserError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("length"), std::string::npos) << m;
    EXPECT_NE(m.find("length = [Lx, Ly]"), std::string::npos) << m;
  }
  EXPECT_THROW(read(kCavity, {"fluid.grid=[8, 4, 2]"}), fsi::UserError);  // two lengths need nz = 1
}

TEST(FluidRunConfig, GuardScaleIsTheLidSpeed) {
  EXPECT_DOUBLE_EQ(read(kCavity).velocity_scale, 10.0);
  EXPECT_DOUBLE_EQ(read(kCavity, {"fluid.velocity_scale=2.0"}).velocity_scale, 2.0);
}

TEST(FluidSteadyStop, StopsOnlyWhenTheFlowNoLongerChanges) {
  // A decaying Taylor–Green vortex (k² = 2) changes at ν k² U0 = 0.02 m/s²: a tolerance above
  // that stops it after the first step, one below does not; a fluid at rest stops after one.
  const std::string tgv = R"(
[run]
end_time = 0.5
[fluid]
grid = [16, 16, 1]
length = [6.283185307179586, 6.283185307179586]
nu = 0.01
rho = 1.0
dt = 0.05
init = "taylor-green"
)";
  {
    FluidDriver d(read(tgv, {"fluid.steady_tolerance=0.05"}), MPI_COMM_WORLD, {});
    EXPECT_EQ(d.run(), 1);
    EXPECT_TRUE(d.steady());
    EXPECT_GT(d.diagnostics().max_du_dt, 0.0);
  }
  {
    FluidDriver d(read(tgv, {"fluid.steady_tolerance=0.01"}), MPI_COMM_WORLD, {});
    EXPECT_EQ(d.run(), 10);
    EXPECT_FALSE(d.steady());
    EXPECT_NEAR(d.diagnostics().max_du_dt, 0.02 * std::exp(-0.02 * 0.5), 0.002);
  }
  {
    FluidDriver d(read(tgv, {"fluid.steady_tolerance=1e-12", "fluid.init=\"rest\""}), MPI_COMM_WORLD, {});
    EXPECT_EQ(d.run(), 1);
    EXPECT_TRUE(d.steady());
  }
}
