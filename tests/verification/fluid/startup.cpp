// Start-up of plane Poiseuille flow from rest under a constant pressure gradient G (issue 3):
//   u(y,t) = G/(2μ) y(h−y) − Σ_{k odd} 4Gh²/(μπ³k³) sin(kπy/h) exp(−k²π²νt/h²)
// (Fourier series solution of the diffusion equation). Explicit diffusion, t = 0.05 h²/ν,
// N = 16 ... 128 across the channel: the max error falls at 2nd order (1.92, 1.96, 1.98).
#include <cmath>
#include <numbers>

#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

int startup(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_poiseuille_startup");
  std::vector<double> errors;
  const std::vector<int> sizes = {16, 32, 64, 128};
  for (int n : sizes) {
    const double dx = 1.0 / n;
    auto cfg = load_config(ctx, "fluid_poiseuille.toml",
                           {"fluid.forcing=\"pressure-gradient\"", "fluid.diffusion=\"explicit\"",
                            "fluid.grid=[2," + std::to_string(n) + ",2]",
                            "fluid.length=" + real_list({2 * dx, 1.0, 2 * dx}), "fluid.max_dt=0",
                            "fluid.end_time=0.5"});
    auto d = run_scene(ctx, cfg);
    const Grid& g = d->grid();
    const double h = g.length[1], nu = cfg.settings.nu, mu = nu * cfg.settings.rho;
    const double G = cfg.settings.pressure_gradient, t = d->state().time;
    const double pi = std::numbers::pi;
    auto exact = [&](double, double y, double) {
      double u = G / (2 * mu) * y * (h - y);
      for (int k = 1; k < 400; k += 2)
        u -= 4 * G * h * h / (mu * pi * pi * pi * k * k * k) * std::sin(k * pi * y / h) *
             std::exp(-k * k * pi * pi * nu * t / (h * h));
      return u;
    };
    const double peak = exact(0, 0.5 * h, 0);
    const double err = max_error(*d, 0, exact) / peak;
    errors.push_back(err);
    m.value("max_rel_error_N" + std::to_string(n), err);
  }
  for (std::size_t q = 1; q < errors.size(); ++q)
    m.add({"observed_order_N" + std::to_string(sizes[q - 1]) + "_" + std::to_string(sizes[q]),
           std::log2(errors[q - 1] / errors[q]), 1.9, 0.0, Check::Kind::AtLeast});
  m.add({"finest_observed_order_N64_128", std::log2(errors[2] / errors[3]), 1.95, 0.0,
         Check::Kind::AtLeast});
  m.add({"max_rel_error_N64", errors[2], 1e-3, 0.0, Check::Kind::AtMost});
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
