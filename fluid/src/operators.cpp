// Kernels: tight loops over contiguous x-lines, pointer offsets for the neighbours.
#include "fluid/operators.hpp"

#include <algorithm>
#include <cmath>

namespace fsi::fluid {

void momentum_rhs(const Velocity& vel, double nu, bool with_diffusion, const Grid& grid,
                  Velocity& out) {
  const Field& U = vel.u;
  const int nx = U.nx(), ny = U.ny(), nz = U.nz();
  const std::ptrdiff_t sy = std::ptrdiff_t(U.stride_y()), sz = std::ptrdiff_t(U.stride_z());
  const double q = 0.25 / grid.spacing;  // the 1/4 of the two-point averages, over Δ
  const double dn = with_diffusion ? nu / (grid.spacing * grid.spacing) : 0.0;
  const double* __restrict u = vel.u.data();
  const double* __restrict v = vel.v.data();
  const double* __restrict w = vel.w.data();
  double* __restrict du = out.u.data();
  double* __restrict dv = out.v.data();
  double* __restrict dw = out.w.data();
  for (int k = 1; k <= nz; ++k)
    for (int j = 1; j <= ny; ++j) {
      const std::ptrdiff_t row = std::ptrdiff_t(U.index(0, j, k));
      for (int i = 1; i <= nx; ++i) {
        const std::ptrdiff_t c = row + i;
        // u on the east face of cell (i,j,k)
        {
          const double uc = u[c], ue = u[c + 1], uw = u[c - 1], un = u[c + sy], us = u[c - sy],
                       ut = u[c + sz], ub = u[c - sz];
          const double adv = (uc + ue) * (uc + ue) - (uw + uc) * (uw + uc) +
                             (uc + un) * (v[c] + v[c + 1]) - (us + uc) * (v[c - sy] + v[c + 1 - sy]) +
                             (uc + ut) * (w[c] + w[c + 1]) - (ub + uc) * (w[c - sz] + w[c + 1 - sz]);
          du[c] = -q * adv + dn * (ue + uw + un + us + ut + ub - 6.0 * uc);
        }
        // v on the north face
        {
          const double vc = v[c], ve = v[c + 1], vw = v[c - 1], vn = v[c + sy], vs = v[c - sy],
                       vt = v[c + sz], vb = v[c - sz];
          const double adv = (vc + ve) * (u[c] + u[c + sy]) - (vw + vc) * (u[c - 1] + u[c - 1 + sy]) +
                             (vc + vn) * (vc + vn) - (vs + vc) * (vs + vc) +
                             (vc + vt) * (w[c] + w[c + sy]) - (vb + vc) * (w[c - sz] + w[c - sz + sy]);
          dv[c] = -q * adv + dn * (ve + vw + vn + vs + vt + vb - 6.0 * vc);
        }
        // w on the top face
        {
          const double wc = w[c], we = w[c + 1], ww = w[c - 1], wn = w[c + sy], ws = w[c - sy],
                       wt = w[c + sz], wb = w[c - sz];
          const double adv = (wc + we) * (u[c] + u[c + sz]) - (ww + wc) * (u[c - 1] + u[c - 1 + sz]) +
                             (wc + wn) * (v[c] + v[c + sz]) - (ws + wc) * (v[c - sy] + v[c - sy + sz]) +
                             (wc + wt) * (wc + wt) - (wb + wc) * (wb + wc);
          dw[c] = -q * adv + dn * (we + ww + wn + ws + wt + wb - 6.0 * wc);
        }
      }
    }
}

void laplacian(const Field& f, const Grid& grid, Field& out) {
  const std::ptrdiff_t sy = std::ptrdiff_t(f.stride_y()), sz = std::ptrdiff_t(f.stride_z());
  const double s = 1.0 / (grid.spacing * grid.spacing);
  const double* __restrict a = f.data();
  double* __restrict o = out.data();
  for (int k = 1; k <= f.nz(); ++k)
    for (int j = 1; j <= f.ny(); ++j) {
      const std::ptrdiff_t row = std::ptrdiff_t(f.index(0, j, k));
      for (int i = 1; i <= f.nx(); ++i) {
        const std::ptrdiff_t c = row + i;
        o[c] = s * (a[c + 1] + a[c - 1] + a[c + sy] + a[c - sy] + a[c + sz] + a[c - sz] - 6.0 * a[c]);
      }
    }
}

void divergence(const Velocity& vel, const Grid& grid, Field& div) {
  const Field& U = vel.u;
  const std::ptrdiff_t sy = std::ptrdiff_t(U.stride_y()), sz = std::ptrdiff_t(U.stride_z());
  const double s = 1.0 / grid.spacing;
  const double* __restrict u = vel.u.data();
  const double* __restrict v = vel.v.data();
  const double* __restrict w = vel.w.data();
  double* __restrict o = div.data();
  for (int k = 1; k <= U.nz(); ++k)
    for (int j = 1; j <= U.ny(); ++j) {
      const std::ptrdiff_t row = std::ptrdiff_t(U.index(0, j, k));
      for (int i = 1; i <= U.nx(); ++i) {
        const std::ptrdiff_t c = row + i;
        o[c] = s * ((u[c] - u[c - 1]) + (v[c] - v[c - sy]) + (w[c] - w[c - sz]));
      }
    }
}

double max_abs_divergence_local(const Velocity& vel, const Grid& grid) {
  const Field& U = vel.u;
  const std::ptrdiff_t sy = std::ptrdiff_t(U.stride_y()), sz = std::ptrdiff_t(U.stride_z());
  const double* u = vel.u.data();
  const double* v = vel.v.data();
  const double* w = vel.w.data();
  double m = 0.0;
  for (int k = 1; k <= U.nz(); ++k)
    for (int j = 1; j <= U.ny(); ++j) {
      const std::ptrdiff_t row = std::ptrdiff_t(U.index(0, j, k));
      for (int i = 1; i <= U.nx(); ++i) {
        const std::ptrdiff_t c = row + i;
        const double d = (u[c] - u[c - 1]) + (v[c] - v[c - sy]) + (w[c] - w[c - sz]);
        // NaN must propagate: std::max would drop it.
        if (!(std::abs(d) <= m)) m = std::abs(d);
      }
    }
  return m / grid.spacing;
}

void subtract_gradient(const Field& phi, double factor, const Grid& grid, Velocity& vel) {
  const std::ptrdiff_t sy = std::ptrdiff_t(phi.stride_y()), sz = std::ptrdiff_t(phi.stride_z());
  const double s = factor / grid.spacing;
  const double* __restrict p = phi.data();
  double* __restrict u = vel.u.data();
  double* __restrict v = vel.v.data();
  double* __restrict w = vel.w.data();
  for (int k = 1; k <= phi.nz(); ++k)
    for (int j = 1; j <= phi.ny(); ++j) {
      const std::ptrdiff_t row = std::ptrdiff_t(phi.index(0, j, k));
      for (int i = 1; i <= phi.nx(); ++i) {
        const std::ptrdiff_t c = row + i;
        const double pc = p[c];
        u[c] -= s * (p[c + 1] - pc);
        v[c] -= s * (p[c + sy] - pc);
        w[c] -= s * (p[c + sz] - pc);
      }
    }
}

}  // namespace fsi::fluid

namespace fsi::fluid {

void rk_increment(const Field& H, const Field& H_old, const Field& p, int c, double a, double b,
                  double g, double source, Field& target, bool accumulate) {
  const std::ptrdiff_t s = c == 0 ? 1 : std::ptrdiff_t(c == 1 ? p.stride_y() : p.stride_z());
  const double* __restrict h = H.data();
  const double* __restrict ho = H_old.data();
  const double* __restrict pp = p.data();
  double* __restrict t = target.data();
  for (int k = 1; k <= p.nz(); ++k)
    for (int j = 1; j <= p.ny(); ++j) {
      const std::ptrdiff_t row = std::ptrdiff_t(p.index(0, j, k));
      if (accumulate) {
        for (int i = 1; i <= p.nx(); ++i) {
          const std::ptrdiff_t q = row + i;
          t[q] += a * h[q] + b * ho[q] - g * (pp[q + s] - pp[q]) + source;
        }
      } else {
        for (int i = 1; i <= p.nx(); ++i) {
          const std::ptrdiff_t q = row + i;
          t[q] = a * h[q] + b * ho[q] - g * (pp[q + s] - pp[q]) + source;
        }
      }
    }
}

void add_constant(Field& f, double value) {
  double* a = f.data();
  for (int k = 1; k <= f.nz(); ++k)
    for (int j = 1; j <= f.ny(); ++j) {
      const std::size_t row = f.index(0, j, k);
      for (int i = 1; i <= f.nx(); ++i) a[row + i] += value;
    }
}

}  // namespace fsi::fluid
