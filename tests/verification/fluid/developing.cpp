// Developing channel with Poiseuille inflow and outflow, from rest (issue 3), Re_b = 10 and 100:
// - global mass conservation |Q_out − Q_in|/Q_in ≤ 1e-12 after every step (the projection makes
//   every cell divergence-free, so the boundary fluxes balance to round-off);
// - max|∇·u|Δ/U_b ≤ 1e-12 after every step;
// - outlet profile = inflow profile within discretisation error: the discrete fully developed
//   profile differs from the sampled parabola by O(Δ²) (≤ 3/n² of the peak, from the shifted
//   discrete solution u_j = G/(2μ)y(h−y) + GΔ²/(8μ));
// - the developed region's pressure gradient vs the discrete Poiseuille value
//   −12μU_b/h²/(1 + 2/n²) within 2/n² (the O(Δ²) gap between sampled and discrete profiles).
#include <cmath>

#include "fluid/bc.hpp"
#include "fluid/flux.hpp"
#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

int developing(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_channel_inout");
  struct Variant {
    std::string name;
    std::vector<std::string> overrides;
  };
  const std::vector<Variant> variants = {
      {"Re10", {}},
      {"Re100", {"fluid.nu=0.01", "fluid.diffusion=\"implicit\"", "fluid.end_time=150.0"}}};
  for (const auto& v : variants) {
    auto cfg = load_config(ctx, "fluid_channel_inout.toml", v.overrides);
    FluidDriver d(cfg, ctx.comm, {});
    d.prepare();
    double worst_mass = 0.0, worst_div = 0.0;
    while (!d.finished()) {
      d.advance(d.next_dt());
      const auto f = boundary_fluxes(d.state().vel, cfg.bc, d.grid(), d.comm());
      worst_mass = std::max(worst_mass, std::abs(f.out - f.in) / std::abs(f.in));
      worst_div = std::max(worst_div, d.diagnostics().max_divergence * d.grid().spacing /
                                          cfg.settings.bulk_velocity);
    }
    const Grid& g = d.grid();
    m.add({v.name + "_mass_conservation_max_rel", worst_mass, 0.0, 1e-12, Check::Kind::AbsDiff});
    m.add({v.name + "_max_div_dx_over_U", worst_div, 0.0, 1e-12, Check::Kind::AbsDiff});
    // Outlet (last face) vs inflow profile, at every cross-section point of this rank.
    InflowShape shape(cfg.bc, g, 0);
    double diff = 0.0, dev = 0.0;
    const int n = g.n_global[1];
    const double h = g.length[1], mu = cfg.settings.nu * cfg.settings.rho, ub = cfg.settings.bulk_velocity;
    const double G = 12.0 * mu * ub / (h * h) / (1.0 + 2.0 / (double(n) * n));
    if (g.at_hi[0])
      for (int k = 1; k <= g.n_local[2]; ++k)
        for (int j = 1; j <= g.n_local[1]; ++j) {
          const double y = g.centre(1, j);
          const double u = d.state().vel.u(g.n_local[0], j, k);
          diff = std::max(diff, std::abs(u - shape(y, g.centre(2, k))));
          const double developed = G / (2 * mu) * y * (h - y) + G * g.spacing * g.spacing / (8 * mu);
          dev = std::max(dev, std::abs(u - developed));
        }
    double r[2] = {diff, dev};
    MPI_Allreduce(MPI_IN_PLACE, r, 2, MPI_DOUBLE, MPI_MAX, d.comm());
    const double peak = 1.5 * ub;
    m.add({v.name + "_outlet_vs_inflow_profile_max_rel", r[0] / peak, 3.0 / (double(n) * n), 0.0,
           Check::Kind::AtMost});
    m.value(v.name + "_outlet_vs_discrete_developed_max_rel", r[1] / peak);
    // Pressure gradient between the planes at x = L/4 and 3L/4 (developed region).
    const int i1 = g.n_global[0] / 4, i2 = 3 * g.n_global[0] / 4;
    const double p1 = plane_mean(d.state().p, 0, i1, g, d.comm());
    const double p2 = plane_mean(d.state().p, 0, i2, g, d.comm());
    const double dpdx = (p2 - p1) / ((i2 - i1) * g.spacing);
    // Tolerance 2/n²: the sampled inflow parabola is the continuous solution (dp/dx = −12μU_b/h²),
    // which differs from the discrete one by that much; at Re_b = 100 it relaxes only over ~L.
    m.add({v.name + "_dpdx_developed_vs_discrete_poiseuille", dpdx, -G, 2.0 / (double(n) * n),
           Check::Kind::RelDiff});
    m.value(v.name + "_steps", double(d.state().step));
    m.value(v.name + "_end_time_s", d.state().time);
  }
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
