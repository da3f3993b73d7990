// The IBM hook sits between predictor and projection and sees each substep's share γ_r Δt:
// a hook adding a uniform acceleration q (û = u* + γ_r Δt q) to a fluid at rest in a periodic
// box must give u = Δt q after one step (Σ γ_r = 1), uniform and divergence-free.
#include <gtest/gtest.h>
#include <mpi.h>

#include <fftw3.h>

#include <cmath>

#include "fluid/driver.hpp"

using namespace fsi::fluid;

namespace {
class UniformPush : public ForcingHook {
 public:
  explicit UniformPush(double q) : q_(q) {}
  void apply(Velocity& u_star, double dt_sub, double) override {
    ++calls;
    dt_total += dt_sub;
    for (int k = 1; k <= u_star.u.nz(); ++k)
      for (int j = 1; j <= u_star.u.ny(); ++j)
        for (int i = 1; i <= u_star.u.nx(); ++i) u_star.u(i, j, k) += dt_sub * q_;
  }
  int calls = 0;
  double dt_total = 0.0;

 private:
  double q_;
};
}  // namespace

TEST(ForcingHook, CalledPerSubstepWithItsShareOfDt) {
  RunConfig c;
  c.cells = {8, 8, 8};
  c.length = {1.0, 1.0, 1.0};
  c.settings.nu = 0.01;
  c.settings.rho = 1.0;
  c.steps = 1;
  c.fftw_flags = FFTW_ESTIMATE;
  FluidDriver d(c, MPI_COMM_WORLD, {});
  UniformPush push(2.0);
  d.stepper().set_forcing_hook(&push);
  d.prepare();
  d.advance(0.01);
  EXPECT_EQ(push.calls, 3);
  EXPECT_NEAR(push.dt_total, 0.01, 1e-15);
  const Field& u = d.state().vel.u;
  for (int k = 1; k <= u.nz(); ++k)
    for (int j = 1; j <= u.ny(); ++j)
      for (int i = 1; i <= u.nx(); ++i) ASSERT_NEAR(u(i, j, k), 0.02, 1e-14);
  EXPECT_LT(d.diagnostics().max_divergence, 1e-12);
}
