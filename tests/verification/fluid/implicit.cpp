// Implicit diffusion (issue 3): at Re_b = 10 a time step 10× above the explicit viscous limit
// 1.65/12 Δ²/ν stays stable and accurate.
// (1) Start-up of the periodic channel from rest (32 cells across): the implicit run at 10× the
//     limit vs the series solution, next to the explicit run at the limit: its error stays
//     within 2× the explicit one (which is spatial, O(Δ²)), and the explicit scheme itself at 10×
//     the limit is refused (UserError naming the limit).
// (2) Developing channel (Poiseuille inflow/outflow) to steady state at 10× the limit: same steady
//     field as the explicit run to 1e-8 (the steady state does not depend on Δt).
#include <cmath>
#include <numbers>

#include "fluid/timestep.hpp"
#include "fsi/error.hpp"
#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

int implicit_diffusion(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_implicit_diffusion");
  const int n = 32;
  const double dx = 1.0 / n, nu = 0.1;
  const double limit = 1.65 / 12.0 * dx * dx / nu;
  const double pi = std::numbers::pi;
  auto startup = [&](const std::string& diffusion, double dt, bool allow) {
    std::vector<std::string> ov = {"fluid.forcing=\"pressure-gradient\"", "fluid.diffusion=\"" + diffusion + "\"",
                                   "fluid.grid=[2," + std::to_string(n) + ",2]",
                                   "fluid.length=" + real_list({2 * dx, 1.0, 2 * dx}),
                                   "fluid.end_time=0.5", "fluid.max_dt=0"};
    auto cfg = load_config(ctx, "fluid_poiseuille.toml", ov);
    cfg.dt = dt;
    cfg.allow_unstable_dt = allow;
    return cfg;
  };
  std::vector<double> err(2);
  for (int q = 0; q < 2; ++q) {
    auto cfg = q == 0 ? startup("explicit", limit, false) : startup("implicit", 10 * limit, false);
    auto d = run_scene(ctx, cfg);
    const double G = cfg.settings.pressure_gradient, mu = nu * cfg.settings.rho, t = d->state().time;
    auto exact = [&](double, double y, double) {
      double u = G / (2 * mu) * y * (1 - y);
      for (int k = 1; k < 400; k += 2)
        u -= 4 * G / (mu * pi * pi * pi * k * k * k) * std::sin(k * pi * y) * std::exp(-k * k * pi * pi * nu * t);
      return u;
    };
    err[q] = max_error(*d, 0, exact) / exact(0, 0.5, 0);
    m.value(q == 0 ? "startup_explicit_dt_limit_max_rel_error" : "startup_implicit_10x_max_rel_error", err[q]);
    m.value(q == 0 ? "startup_explicit_steps" : "startup_implicit_steps", double(d->state().step));
  }
  m.add({"startup_implicit_10x_error_over_explicit", err[1] / err[0], 2.0, 0.0, Check::Kind::AtMost});
  bool refused = false;
  try {
    auto cfg = startup("explicit", 10 * limit, false);
    FluidDriver d(cfg, ctx.comm, {});
    d.prepare();
  } catch (const UserError&) {
    refused = true;
  }
  m.add({"explicit_10x_limit_refused", refused ? 1.0 : 0.0, 1.0, 0.0, Check::Kind::AtLeast});

  // (2) developing channel, 16 cells across (Δ = 1/16).
  const double dx2 = 1.0 / 16, limit2 = 1.65 / 12.0 * dx2 * dx2 / nu;
  std::vector<std::vector<double>> fields;
  for (const std::string diffusion : {"explicit", "implicit"}) {
    auto cfg = load_config(ctx, "fluid_channel_inout.toml",
                           {"fluid.diffusion=\"" + diffusion + "\"", "fluid.end_time=20.0"});
    cfg.dt = diffusion == "explicit" ? limit2 : 10 * limit2;
    auto d = run_scene(ctx, cfg);
    const Grid& g = d->grid();
    std::vector<double> f;
    for (int k = 1; k <= g.n_local[2]; ++k)
      for (int j = 1; j <= g.n_local[1]; ++j)
        for (int i = 1; i <= g.n_local[0]; ++i) f.push_back(d->state().vel.u(i, j, k));
    fields.push_back(f);
    m.value("inout_" + diffusion + "_steps", double(d->state().step));
  }
  double diff = 0.0;
  for (std::size_t i = 0; i < fields[0].size(); ++i) diff = std::max(diff, std::abs(fields[0][i] - fields[1][i]));
  MPI_Allreduce(MPI_IN_PLACE, &diff, 1, MPI_DOUBLE, MPI_MAX, ctx.comm);
  m.add({"inout_steady_implicit_10x_vs_explicit_max_diff_over_Ub", diff, 0.0, 1e-10, Check::Kind::AbsDiff});
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
