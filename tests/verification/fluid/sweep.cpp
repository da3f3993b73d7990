// Run time against error (issue 3): (wall time, error) pairs over grid, explicit vs implicit
// diffusion and Δt, for the 2D Taylor–Green vortex (L2 error of u vs the exact vortex at t = 1)
// and the developing channel at Re_b = 10 (max error of the outlet profile vs the continuous
// Poiseuille parabola at t = 10 h/U_b). Writes OUT_DIR/fluid_sweep.csv; tools/plot_fluid_sweep.py
// plots it and prints rows for bench/RESULTS.md. Not a pass/fail check (metrics.json has the
// number of runs and the cheapest setting per error decade as values).
#include <cmath>
#include <fstream>
#include <numbers>

#include "fluid/init.hpp"
#include "fluid/timestep.hpp"
#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

int sweep(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_sweep");
  std::ofstream csv;
  if (ctx.rank == 0) {
    std::filesystem::create_directories(ctx.out_dir);
    csv.open(ctx.out_dir / "fluid_sweep.csv");
    csv << "case,cells_across,diffusion,dt_s,dt_over_viscous_limit,steps,wall_s,error\n";
  }
  int runs = 0;
  const double two_pi = 2 * std::numbers::pi;
  const std::vector<int> tgv_sizes = ctx.slow ? std::vector<int>{16, 32, 64, 128} : std::vector<int>{16, 32, 64};
  for (int n : tgv_sizes)
    for (const std::string diffusion : {"explicit", "implicit"})
      for (double dt : {0.01, 0.02, 0.05, 0.1, 0.2}) {
        auto cfg = load_config(ctx, "fluid_tgv.toml",
                               {"fluid.grid=[" + std::to_string(n) + "," + std::to_string(n) + ",1]",
                                "fluid.length=" + real_list({two_pi, two_pi, two_pi / n}),
                                "fluid.diffusion=\"" + diffusion + "\"", "fluid.allow_unstable_dt=true"});
        cfg.dt = dt;
        const double h = two_pi / n;
        const double visc = 1.65 / 12.0 * h * h / cfg.settings.nu;
        const double conv = std::sqrt(3.0) * h / 2.0;
        if (dt > conv || (diffusion == "explicit" && dt > visc)) continue;  // unstable: skip
        const double w0 = wall_seconds();
        auto d = run_scene(ctx, cfg);
        const double wall = wall_seconds() - w0;
        const double t = d->state().time;
        const Grid& g = d->grid();
        const double err = l2_error(*d, 0, [&](double x, double y, double) {
          return taylor_green(0, x, y, t, g, cfg.settings.nu, cfg.settings.rho, cfg.init.velocity);
        });
        if (ctx.rank == 0)
          csv << "tgv," << n << "," << diffusion << "," << dt << "," << dt / visc << ","
              << d->state().step << "," << wall << "," << err << "\n";
        ++runs;
      }
  for (int n : {8, 16, 32})
    for (const std::string diffusion : {"explicit", "implicit"})
      for (double factor : {0.5, 1.0, 4.0, 10.0, 30.0}) {
        const double h = 1.0 / n, nu = 0.1;
        const double visc = 1.65 / 12.0 * h * h / nu;
        const double dt = factor * visc;
        if (diffusion == "explicit" && factor > 1.0) continue;
        if (dt > std::sqrt(3.0) * h / 1.5) continue;
        auto cfg = load_config(ctx, "fluid_channel_inout.toml",
                               {"fluid.grid=[" + std::to_string(2 * n) + "," + std::to_string(n) + ",2]",
                                "fluid.length=" + real_list({2.0, 1.0, 2.0 / n}),
                                "fluid.diffusion=\"" + diffusion + "\""});
        cfg.dt = dt;
        const double w0 = wall_seconds();
        auto d = run_scene(ctx, cfg);
        const double wall = wall_seconds() - w0;
        const Grid& g = d->grid();
        double err = 0.0;
        if (g.at_hi[0])
          for (int j = 1; j <= g.n_local[1]; ++j) {
            const double y = g.centre(1, j);
            err = std::max(err, std::abs(d->state().vel.u(g.n_local[0], j, 1) - 6.0 * y * (1.0 - y)));
          }
        MPI_Allreduce(MPI_IN_PLACE, &err, 1, MPI_DOUBLE, MPI_MAX, d->comm());
        if (ctx.rank == 0)
          csv << "channel_inout," << n << "," << diffusion << "," << dt << "," << factor << ","
              << d->state().step << "," << wall << "," << err << "\n";
        ++runs;
      }
  m.value("runs", runs);
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
