// Projection: after every step max|∇·u| Δ/U ≤ 1e-12 for every boundary combination the solver
// supports (issue 3), with explicit and implicit diffusion. The reference is exact
// incompressibility of the discrete field: the Poisson solve is direct, so only round-off remains.
#include <cmath>

#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

int divergence_free(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_divergence_bc_combinations");
  struct Combo {
    std::string name;
    std::vector<std::string> bc;  // x_lo x_hi y_lo y_hi z_lo z_hi
    std::vector<std::string> extra;
  };
  const std::vector<Combo> combos = {
      {"periodic", {"periodic", "periodic", "periodic", "periodic", "periodic", "periodic"}, {}},
      {"channel_walls_y", {"periodic", "periodic", "wall", "wall", "periodic", "periodic"},
       {"fluid.forcing=\"flow-rate\""}},
      {"channel_pressure_gradient", {"periodic", "periodic", "wall", "wall", "periodic", "periodic"},
       {"fluid.forcing=\"pressure-gradient\"", "fluid.pressure_gradient=0.5"}},
      {"free_slip_y", {"periodic", "periodic", "free-slip", "free-slip", "periodic", "periodic"}, {}},
      {"wall_free_slip_y", {"periodic", "periodic", "wall", "free-slip", "periodic", "periodic"}, {}},
      {"duct_walls_yz", {"periodic", "periodic", "wall", "wall", "wall", "wall"},
       {"fluid.forcing=\"flow-rate\""}},
      {"lid_cavity", {"wall", "wall", "wall", "wall", "wall", "wall"},
       {"fluid.bc.y_hi_velocity=[1.0, 0.0, 0.0]"}},
      {"inflow_outflow_walls_y", {"inflow", "outflow", "wall", "wall", "periodic", "periodic"}, {}},
      {"inflow_outflow_convective", {"inflow", "outflow", "wall", "wall", "periodic", "periodic"},
       {"fluid.bc.outflow=\"convective\""}},
      {"inflow_outflow_flux_correction", {"inflow", "outflow", "wall", "wall", "periodic", "periodic"},
       {"fluid.bc.outflow_flux_correction=true"}},
      {"inflow_outflow_uniform_free_slip",
       {"inflow", "outflow", "free-slip", "free-slip", "wall", "wall"},
       {"fluid.bc.inflow_profile=\"uniform\""}},
      {"inflow_outflow_duct", {"inflow", "outflow", "wall", "wall", "wall", "wall"}, {}},
      {"outflow_y_walls_x", {"wall", "wall", "free-slip", "outflow", "periodic", "periodic"}, {}},
  };
  static const char* faces[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
  for (const auto& c : combos)
    for (const std::string diffusion : {"explicit", "implicit"}) {
      std::vector<std::string> ov = c.extra;
      for (int f = 0; f < 6; ++f) ov.push_back(std::string("fluid.bc.") + faces[f] + "=\"" + c.bc[f] + "\"");
      ov.push_back("fluid.diffusion=\"" + diffusion + "\"");
      auto cfg = load_config(ctx, "fluid_bc_combos.toml", ov);
      FluidDriver d(cfg, ctx.comm, {});
      d.prepare();
      double worst = 0.0;
      while (!d.finished()) {
        d.advance(d.next_dt());
        worst = std::max(worst, d.diagnostics().max_divergence * d.grid().spacing / cfg.velocity_scale);
      }
      m.add({c.name + "_" + diffusion + "_max_div_dx_over_U", worst, 0.0, 1e-12, Check::Kind::AbsDiff});
    }
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
