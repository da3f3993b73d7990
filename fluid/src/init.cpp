#include "fluid/init.hpp"

#include <cmath>
#include <numbers>

#include "fsi/error.hpp"

namespace fsi::fluid {

InitKind parse_init_kind(const std::string& name) {
  if (name == "rest") return InitKind::Rest;
  if (name == "taylor-green") return InitKind::TaylorGreen;
  if (name == "poiseuille") return InitKind::Poiseuille;
  throw UserError("unknown fluid.init \"" + name + "\" (rest, taylor-green, poiseuille)");
}

double taylor_green(int c, double x, double y, double t, const Grid& grid, double nu, double rho,
                    double u0) {
  const double a = 2.0 * std::numbers::pi / grid.length[0];
  const double b = 2.0 * std::numbers::pi / grid.length[1];
  const double decay = std::exp(-nu * (a * a + b * b) * t);
  switch (c) {
    case 0: return u0 * std::sin(a * x) * std::cos(b * y) * decay;
    case 1: return -u0 * (a / b) * std::cos(a * x) * std::sin(b * y) * decay;
    case 3:
      return -0.25 * rho * u0 * u0 * (std::cos(2 * a * x) + (a / b) * (a / b) * std::cos(2 * b * y)) *
             decay * decay;
    default: return 0.0;
  }
}

void initialise(FluidState& s, const Grid& grid, const BoundaryConditions& bc,
                const FluidSettings& settings, const InitOptions& options) {
  s.vel.u.fill(0.0);
  s.vel.v.fill(0.0);
  s.vel.w.fill(0.0);
  s.p.fill(0.0);
  const auto& n = grid.n_local;
  if (options.kind == InitKind::TaylorGreen) {
    for (int k = 1; k <= n[2]; ++k)
      for (int j = 1; j <= n[1]; ++j)
        for (int i = 1; i <= n[0]; ++i) {
          const double xc = grid.centre(0, i), yc = grid.centre(1, j);
          const double xf = grid.face(0, i), yf = grid.face(1, j);
          s.vel.u(i, j, k) = taylor_green(0, xf, yc, 0.0, grid, settings.nu, settings.rho, options.velocity);
          s.vel.v(i, j, k) = taylor_green(1, xc, yf, 0.0, grid, settings.nu, settings.rho, options.velocity);
          s.p(i, j, k) = taylor_green(3, xc, yc, 0.0, grid, settings.nu, settings.rho, options.velocity);
        }
  } else if (options.kind == InitKind::Poiseuille) {
    const int f = settings.flow_dir;
    int wall_dir = -1;
    for (int d = 0; d < 3; ++d)
      if (d != f && bc.at(d, 0).kind == BcKind::Wall && bc.at(d, 1).kind == BcKind::Wall) {
        wall_dir = d;
        break;
      }
    const double ub = settings.bulk_velocity;
    for (int k = 1; k <= n[2]; ++k)
      for (int j = 1; j <= n[1]; ++j)
        for (int i = 1; i <= n[0]; ++i) {
          double val = ub;
          if (wall_dir >= 0) {
            const int idx[3] = {i, j, k};
            const double e = grid.centre(wall_dir, idx[wall_dir]) / grid.length[wall_dir];
            const int nw = grid.n_global[wall_dir];
            val = ub * 6.0 * e * (1.0 - e) / (1.0 + 0.5 / (double(nw) * nw));
          }
          s.vel[f](i, j, k) = val;
        }
  }
}

}  // namespace fsi::fluid
