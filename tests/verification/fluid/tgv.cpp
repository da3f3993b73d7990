// 2D Taylor–Green vortex, [0, 2π]², ν = 0.01, Δt = 0.01, t = 1 (issue 3). References: the exact
// decaying vortex (L2 error of u, thresholds of a mature code of the same discretisation, CaNS)
// and the decay rate of the discrete operator, exp(−2ν k'² t) with k'² = (4/Δ²) sin²(kΔ/2).
#include <cmath>
#include <numbers>

#include "fluid/init.hpp"
#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

int tgv(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_tgv");
  std::vector<int> sizes = {16, 32, 64};
  std::vector<double> limits = {1.25e-4, 3.15e-5, 7.87e-6};
  if (ctx.slow) {
    sizes.push_back(128);
    limits.push_back(1.97e-6);
  }
  std::vector<double> errors;
  const double two_pi = 2.0 * std::numbers::pi;
  for (std::size_t q = 0; q < sizes.size(); ++q) {
    const int n = sizes[q];
    const double dz = two_pi / n;
    auto cfg = load_config(ctx, "fluid_tgv.toml",
                           {"fluid.grid=[" + std::to_string(n) + "," + std::to_string(n) + ",1]",
                            "fluid.length=" + real_list({two_pi, two_pi, dz})});
    const double w0 = wall_seconds();
    auto d = run_scene(ctx, cfg);
    const double wall = wall_seconds() - w0;
    const double t = d->state().time, nu = cfg.settings.nu, u0 = cfg.init.velocity;
    const Grid& g = d->grid();
    const double err = l2_error(*d, 0, [&](double x, double y, double) {
      return taylor_green(0, x, y, t, g, nu, cfg.settings.rho, u0);
    });
    errors.push_back(err);
    // The references are quoted to three significant figures: allow half a unit of the last one.
    m.add({"l2_error_u_N" + std::to_string(n) + "_le_ref_3sf", err, limits[q] * (1.0 + 0.005 / 1.25),
           0.0, Check::Kind::AtMost});
    m.value("wall_time_s_N" + std::to_string(n), wall);
    // Decay of the vortex amplitude: projection of u on its initial shape.
    double num = 0.0, den = 0.0;
    const Field& u = d->state().vel.u;
    for (int j = 1; j <= g.n_local[1]; ++j)
      for (int i = 1; i <= g.n_local[0]; ++i) {
        const double shape = std::sin(g.face(0, i)) * std::cos(g.centre(1, j));
        num += u(i, j, 1) * shape;
        den += shape * shape;
      }
    double nd[2] = {num, den};
    MPI_Allreduce(MPI_IN_PLACE, nd, 2, MPI_DOUBLE, MPI_SUM, d->comm());
    const double amplitude = nd[0] / nd[1];
    const double h = g.spacing;
    const double k2_discrete = 4.0 / (h * h) * std::sin(0.5 * h) * std::sin(0.5 * h);
    const double a_discrete = u0 * std::exp(-2.0 * nu * k2_discrete * t);
    const double a_continuous = u0 * std::exp(-2.0 * nu * t);
    m.add({"decay_vs_discrete_rate_N" + std::to_string(n), amplitude, a_discrete, 1e-10,
           Check::Kind::RelDiff});
    m.value("decay_rel_error_vs_continuous_rate_N" + std::to_string(n),
            std::abs(amplitude - a_continuous) / a_continuous);
    m.value("decay_rel_error_vs_discrete_rate_N" + std::to_string(n),
            std::abs(amplitude - a_discrete) / a_discrete);
  }
  for (std::size_t q = 1; q < errors.size(); ++q) {
    const double order = std::log2(errors[q - 1] / errors[q]);
    m.add({"observed_order_N" + std::to_string(sizes[q - 1]) + "_" + std::to_string(sizes[q]), order,
           1.98, 0.0, Check::Kind::AtLeast});
  }
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
