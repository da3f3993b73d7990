// Lid-driven cavity at Re = 100 (configs/cavity.toml, 64 × 64 × 1) run to its steady-state stop,
// against the published centreline velocities of Ghia, Ghia & Shin (1982), J. Comput. Phys. 48,
// 387–411, Tables I and II (129 × 129 multigrid solution of the stream-function–vorticity
// equations): u along the vertical centreline x = L/2 and v along the horizontal one y = L/2 at
// their 17 points (walls excluded). Tolerance: 2% of the lid speed on the largest deviation — a
// second-order scheme at 64² differs from the 129² reference by ~(129/64)² × its own error of
// ~0.3% U plus the reference's (digitised to 5 digits); measured below 1%.
// Also checked on the same scene: the steady stop ends the run before end_time, and a 10 m/s lid
// (cavity at rest, explicit diffusion) gets a first Δt within the convective limit of the lid
// speed and a divergence-guard scale of 10 m/s (issue 9: it used to get 15× the limit).
#include <cmath>

#include "fluid/timestep.hpp"
#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

namespace {
// Ghia et al. 1982, Re = 100: Table I (u at x = 0.5) and Table II (v at y = 0.5).
const double kGhiaY[] = {0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000, 0.4531,
                         0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547};
const double kGhiaU[] = {0.84123,  0.78871,  0.73722,  0.68717,  0.23151,  0.00332,  -0.13641, -0.20581,
                         -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717};
const double kGhiaX[] = {0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000,
                         0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625};
const double kGhiaV[] = {-0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454,
                         0.17527,  0.17507,  0.16077,  0.12317,  0.10890,  0.10091,  0.09233};

// Profile of component c on its centreline face plane (the face at half the box along c) as a
// function of the other in-plane direction t (cell centres), gathered on every rank, with the
// wall values at both ends: positions and values of n + 2 points.
struct Profile {
  std::vector<double> t, value;
  double at(double x) const {
    for (std::size_t q = 1; q < t.size(); ++q)
      if (x <= t[q]) {
        const double w = (x - t[q - 1]) / (t[q] - t[q - 1]);
        return (1.0 - w) * value[q - 1] + w * value[q];
      }
    return value.back();
  }
};

Profile centreline(const FluidDriver& d, int c, int along, double wall_lo, double wall_hi) {
  const Grid& g = d.grid();
  const int n = g.n_global[along];
  std::vector<double> v(std::size_t(n), 0.0);
  const int local_face = g.n_global[c] / 2 - g.offset[c];  // face x_c = L/2 (n even)
  if (local_face >= 1 && local_face <= g.n_local[c])
    for (int q = 1; q <= g.n_local[along]; ++q) {
      int idx[3] = {1, 1, 1};
      idx[c] = local_face;
      idx[along] = q;
      v[std::size_t(g.offset[along] + q - 1)] = d.state().vel[c](idx[0], idx[1], idx[2]);
    }
  MPI_Allreduce(MPI_IN_PLACE, v.data(), n, MPI_DOUBLE, MPI_SUM, d.comm());
  Profile p;
  p.t.push_back(0.0);
  p.value.push_back(wall_lo);
  for (int q = 0; q < n; ++q) {
    p.t.push_back((q + 0.5) * g.spacing);
    p.value.push_back(v[std::size_t(q)]);
  }
  p.t.push_back(g.length[along]);
  p.value.push_back(wall_hi);
  return p;
}
}  // namespace

int cavity(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("cavity");
  {
    // First step of a fast lid: the limits must see the wall before the interior does.
    auto cfg = load_config(ctx, "../cavity.toml",
                           {"fluid.bc.y_hi_velocity=[10.0, 0.0, 0.0]", "fluid.diffusion=\"explicit\"",
                            "fluid.steps=1"});
    FluidDriver d(cfg, ctx.comm, {});
    d.prepare();
    const double dt = d.next_dt();
    const double limit = dt_limits_for_speed(10.0, d.grid(), cfg.settings.nu, true).min();
    m.add({"lid10_first_dt_over_stable_limit", dt / limit, cfg.cfl * (1.0 + 1e-12), 0.0, Check::Kind::AtMost});
    m.add({"lid10_divergence_guard_velocity_scale", cfg.velocity_scale, 10.0, 0.0, Check::Kind::AbsDiff});
  }
  auto cfg = load_config(ctx, "../cavity.toml", {});
  const double w0 = wall_seconds();
  auto d = run_scene(ctx, cfg);
  m.value("wall_time_s_run", wall_seconds() - w0);
  m.value("steps", double(d->state().step));
  m.value("steady_time_s", d->state().time);
  m.add({"steady_stop_before_end_time", d->steady() ? 1.0 : 0.0, 1.0, 0.0, Check::Kind::AbsDiff});
  const double lid = cfg.bc.at(1, 1).wall_velocity[0];
  const Profile u = centreline(*d, 0, 1, 0.0, lid);
  const Profile v = centreline(*d, 1, 0, 0.0, 0.0);
  double du = 0.0, dv = 0.0;
  for (std::size_t q = 0; q < std::size(kGhiaY); ++q) {
    du = std::max(du, std::abs(u.at(kGhiaY[q]) / lid - kGhiaU[q]));
    dv = std::max(dv, std::abs(v.at(kGhiaX[q]) / lid - kGhiaV[q]));
  }
  m.add({"ghia_re100_u_centreline_max_dev_over_U", du, 0.0, 0.02, Check::Kind::AbsDiff});
  m.add({"ghia_re100_v_centreline_max_dev_over_U", dv, 0.0, 0.02, Check::Kind::AbsDiff});
  m.value("u_min_over_U", u.at(0.4531) / lid);
  m.value("v_min_over_U", v.at(0.8047) / lid);
  m.value("v_max_over_U", v.at(0.2344) / lid);
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
