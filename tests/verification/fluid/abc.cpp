// 3D advection: the Arnold–Beltrami–Childress flow in the triperiodic box [0, 2π]³,
//   u = A sin z + C cos y,  v = B sin x + A cos z,  w = C sin y + B cos x  (A = B = C = 1).
// It is a Beltrami field (∇×u = u), so u·∇u = ∇(|u|²/2) − u×(∇×u) = ∇(|u|²/2): the nonlinear
// term is a pure gradient, balanced by the pressure p = −ρ|u|²/2, and the flow decays as
// u(t) = u(0) exp(−νt) exactly (p as exp(−2νt)). Unlike the 2D Taylor–Green case every
// component is advected by the other two in all three directions. Reference: that solution;
// check: observed order of the L2 error of each component ≥ 1.98 (second-order central
// differences) between N = 16, 32, 64 at a fixed Δt (RK3's time error, ~Δt³, is below 1e-6 of
// the spatial one).
#include <cmath>
#include <numbers>

#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {

namespace {
double abc(int c, double x, double y, double z) {
  switch (c) {
    case 0: return std::sin(z) + std::cos(y);
    case 1: return std::sin(x) + std::cos(z);
    default: return std::sin(y) + std::cos(x);
  }
}

void set_abc(FluidDriver& d, double rho) {
  const Grid& g = d.grid();
  FluidState& s = d.state();
  for (int k = 1; k <= g.n_local[2]; ++k)
    for (int j = 1; j <= g.n_local[1]; ++j)
      for (int i = 1; i <= g.n_local[0]; ++i) {
        const double xc = g.centre(0, i), yc = g.centre(1, j), zc = g.centre(2, k);
        s.vel.u(i, j, k) = abc(0, g.face(0, i), yc, zc);
        s.vel.v(i, j, k) = abc(1, xc, g.face(1, j), zc);
        s.vel.w(i, j, k) = abc(2, xc, yc, g.face(2, k));
        const double a = abc(0, xc, yc, zc), b = abc(1, xc, yc, zc), c = abc(2, xc, yc, zc);
        s.p(i, j, k) = -0.5 * rho * (a * a + b * b + c * c);
      }
  d.stepper().fill_velocity_ghosts(s.vel);
  d.stepper().fill_pressure_ghosts(s.p);
}
}  // namespace

int abc_flow(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_abc_3d");
  const std::vector<int> sizes = {16, 32, 64};
  const double two_pi = 2.0 * std::numbers::pi;
  std::array<std::vector<double>, 3> errors;
  static const char* names[3] = {"u", "v", "w"};
  for (int n : sizes) {
    const std::string ns = std::to_string(n);
    auto cfg = load_config(ctx, "fluid_tgv.toml",
                           {"fluid.grid=[" + ns + "," + ns + "," + ns + "]",
                            "fluid.length=" + real_list({two_pi, two_pi, two_pi}), "fluid.nu=0.05",
                            "fluid.init=\"rest\"", "fluid.velocity_scale=1.0", "fluid.end_time=0.5"});
    FluidDriver d(cfg, ctx.comm, {});
    d.prepare();
    set_abc(d, cfg.settings.rho);
    const double w0 = wall_seconds();
    while (!d.finished()) d.advance(d.next_dt());
    m.value("wall_time_s_N" + ns, wall_seconds() - w0);
    const double decay = std::exp(-cfg.settings.nu * d.state().time);
    for (int c = 0; c < 3; ++c) {
      const double e = l2_error(d, c, [&](double x, double y, double z) { return decay * abc(c, x, y, z); });
      errors[std::size_t(c)].push_back(e);
      m.value(std::string("l2_error_") + names[c] + "_N" + ns, e);
    }
    // Pressure up to its mean (the solver fixes the level of p only up to a constant).
    const Grid& g = d.grid();
    double sums[2] = {0.0, 0.0};
    for (int k = 1; k <= g.n_local[2]; ++k)
      for (int j = 1; j <= g.n_local[1]; ++j)
        for (int i = 1; i <= g.n_local[0]; ++i) {
          const double xc = g.centre(0, i), yc = g.centre(1, j), zc = g.centre(2, k);
          sums[0] += d.state().p(i, j, k);
          double q = 0.0;
          for (int c = 0; c < 3; ++c) q += abc(c, xc, yc, zc) * abc(c, xc, yc, zc);
          sums[1] += -0.5 * cfg.settings.rho * q * decay * decay;
        }
    MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, d.comm());
    const double shift = (sums[0] - sums[1]) / double(g.cells_global());
    const double ep = l2_error(d, 3, [&](double x, double y, double z) {
      double q = 0.0;
      for (int c = 0; c < 3; ++c) q += abc(c, x, y, z) * abc(c, x, y, z);
      return -0.5 * cfg.settings.rho * q * decay * decay + shift;
    });
    m.value("l2_error_p_N" + ns, ep);
  }
  for (int c = 0; c < 3; ++c)
    for (std::size_t q = 1; q < sizes.size(); ++q) {
      const auto& e = errors[std::size_t(c)];
      m.add({std::string("observed_order_") + names[c] + "_N" + std::to_string(sizes[q - 1]) + "_" +
                 std::to_string(sizes[q]),
             std::log2(e[q - 1] / e[q]), 1.98, 0.0, Check::Kind::AtLeast});
    }
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
