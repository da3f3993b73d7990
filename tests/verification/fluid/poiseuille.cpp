// Plane Poiseuille flow, walls on cell faces at y = 0 and y = h (issue 3). With the ghost rule
// u_0 = −u_1 the steady discrete solution is the exact parabola shifted up by GΔ²/(8μ):
//   u_j = G/(2μ) y_j (h − y_j) + GΔ²/(8μ),  bulk U_b = G h²/(12μ) (1 + 2/n²).
// Checked to 1e-10 relative at constant flow rate (and its dp/dx) and at constant pressure
// gradient; dp/dx is also compared with the continuous −12μU_b/h² (differs by 2/n²).
// Plus plane Couette flow under a moving wall (exact linear profile).
#include <cmath>

#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

int poiseuille(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_poiseuille");
  for (const std::string forcing : {"flow-rate", "pressure-gradient"}) {
    auto cfg = load_config(ctx, "fluid_poiseuille.toml", {"fluid.forcing=\"" + forcing + "\""});
    auto d = run_scene(ctx, cfg);
    const Grid& g = d->grid();
    const double h = g.length[1], mu = cfg.settings.nu * cfg.settings.rho;
    const int n = g.n_global[1];
    const double G = forcing == "flow-rate"
                         ? 12.0 * mu * cfg.settings.bulk_velocity / (h * h) / (1.0 + 2.0 / (double(n) * n))
                         : cfg.settings.pressure_gradient;
    const double shift = G * g.spacing * g.spacing / (8.0 * mu);
    auto exact = [&](double, double y, double) { return G / (2.0 * mu) * y * (h - y) + shift; };
    const double peak = G * h * h / (8.0 * mu) + shift;
    const double err = max_error(*d, 0, exact) / peak;
    m.add({"steady_" + forcing + "_max_rel_error_vs_shifted_parabola", err, 0.0, 1e-10,
           Check::Kind::AbsDiff});
    m.value("steady_" + forcing + "_time_s", d->state().time);
    m.value("steady_" + forcing + "_steps", double(d->state().step));
    if (forcing == "flow-rate") {
      const double dpdx = d->state().mean_dpdx;
      m.add({"flow_rate_dpdx_vs_discrete", dpdx, -G, 1e-10, Check::Kind::RelDiff});
      const double continuous = -12.0 * mu * cfg.settings.bulk_velocity / (h * h);
      // O(Δ²) discretisation difference 2/n² (plus round-off).
      m.add({"flow_rate_dpdx_vs_continuous_12muUb_h2", dpdx, continuous, 2.0 / (double(n) * n) + 1e-9,
             Check::Kind::RelDiff});
    } else {
      const double ub = d->diagnostics().flow_rate / (g.length[1] * g.length[2]);
      m.add({"pressure_gradient_bulk_velocity", ub, G * h * h / (12.0 * mu) * (1.0 + 2.0 / (double(n) * n)),
             1e-10, Check::Kind::RelDiff});
    }
  }
  {
    // Plane Couette: the y_hi wall moves at U = 1 m/s along x, no forcing. The linear profile
    // u = U y/h satisfies the discrete equations and the moving-wall ghost rule exactly.
    auto cfg = load_config(ctx, "fluid_poiseuille.toml",
                           {"fluid.forcing=\"none\"", "fluid.bc.y_hi_velocity=[1.0, 0.0, 0.0]"});
    auto d = run_scene(ctx, cfg);
    const double h = d->grid().length[1];
    const double err = max_error(*d, 0, [&](double, double y, double) { return y / h; });
    m.add({"steady_couette_moving_wall_max_error_over_U", err, 0.0, 1e-10, Check::Kind::AbsDiff});
  }
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
