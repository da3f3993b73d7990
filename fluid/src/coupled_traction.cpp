#include "fluid/coupled_traction.hpp"

#include <algorithm>
#include <cmath>

namespace fsi::fluid {

namespace {

// One direction of a trilinear stencil: the lower index and the weight of the upper one
// (outside [0, 1] when extrapolating at a block side).
struct Axis {
  int i0 = 0;
  double w = 0.0;
};

// Position type of a staggered quantity along one axis: centre ((offset+i−½)Δ) or face
// ((offset+i)Δ); valid local indices [lo, hi].
Axis axis(double x, double spacing, int offset, bool centre, int lo, int hi) {
  const double s = x / spacing - double(offset) + (centre ? 0.5 : 0.0);
  int i0 = int(std::floor(s));
  i0 = std::clamp(i0, lo, hi - 1);
  return {i0, s - double(i0)};
}

template <class F>
double trilinear(const std::array<Axis, 3>& a, F&& value) {
  double sum = 0.0;
  for (int dk = 0; dk < 2; ++dk) {
    const double wk = dk ? a[2].w : 1.0 - a[2].w;
    for (int dj = 0; dj < 2; ++dj) {
      const double wj = dj ? a[1].w : 1.0 - a[1].w;
      for (int di = 0; di < 2; ++di) {
        const double wi = di ? a[0].w : 1.0 - a[0].w;
        sum += wi * wj * wk * value(a[0].i0 + di, a[1].i0 + dj, a[2].i0 + dk);
      }
    }
  }
  return sum;
}

}  // namespace

TractionSampler::TractionSampler(const Grid& grid, const FluidSettings& settings,
                                 const std::array<bool, 3>& periodic)
    : grid_(grid), settings_(settings), periodic_(periodic) {}

std::array<double, 3> TractionSampler::wrap(const std::array<double, 3>& x) const {
  std::array<double, 3> w = x;
  for (int d = 0; d < 3; ++d)
    if (periodic_[d]) {
      const double L = grid_.length[d];
      w[d] = x[d] - L * std::floor(x[d] / L);
      if (w[d] >= L) w[d] = 0.0;  // round-off of the floor
    }
  return w;
}

bool TractionSampler::owns(const std::array<double, 3>& x) const {
  const auto w = wrap(x);
  for (int d = 0; d < 3; ++d) {
    const double lo = grid_.offset[d] * grid_.spacing;
    const double hi = (grid_.offset[d] + grid_.n_local[d]) * grid_.spacing;
    if (w[d] < lo && !(grid_.at_lo[d] && !periodic_[d])) return false;
    if (w[d] >= hi && !(grid_.at_hi[d] && !periodic_[d])) return false;
  }
  return true;
}

double TractionSampler::mean_gradient(const FluidState& s) const {
  switch (settings_.forcing) {
    case Forcing::PressureGradient:
      return -settings_.pressure_gradient;
    case Forcing::FlowRate:
      return s.mean_dpdx;
    case Forcing::None:
      break;
  }
  return 0.0;
}

double TractionSampler::pressure(const FluidState& s, const std::array<double, 3>& x) const {
  const auto w = wrap(x);
  const auto& n = grid_.n_local;
  std::array<Axis, 3> a;
  for (int e = 0; e < 3; ++e) a[e] = axis(w[e], grid_.spacing, grid_.offset[e], true, 0, n[e] + 1);
  const double p = trilinear(a, [&](int i, int j, int k) { return s.p(i, j, k); });
  // The mean driving gradient acts along the flow direction, in the unwrapped frame.
  return p + mean_gradient(s) * x[settings_.flow_dir];
}

std::array<std::array<double, 3>, 3> TractionSampler::gradient(
    const FluidState& s, const std::array<double, 3>& x) const {
  const auto w = wrap(x);
  const auto& n = grid_.n_local;
  const double h = grid_.spacing;
  std::array<std::array<double, 3>, 3> g{};
  for (int c = 0; c < 3; ++c) {
    const Field& u = s.vel[c];
    for (int d = 0; d < 3; ++d) {
      std::array<Axis, 3> a;
      if (c == d) {
        // ∂u_c/∂x_c at cell centres: (u_c(i) − u_c(i−1))/Δ, centre indices [1, n+1] along c.
        for (int e = 0; e < 3; ++e)
          a[e] = axis(w[e], h, grid_.offset[e], true, e == c ? 1 : 0, n[e] + 1);
        g[c][d] = trilinear(a, [&](int i, int j, int k) {
          const int idx[3] = {i, j, k};
          const int im[3] = {idx[0] - (c == 0), idx[1] - (c == 1), idx[2] - (c == 2)};
          return (u(i, j, k) - u(im[0], im[1], im[2])) / h;
        });
      } else {
        // ∂u_c/∂x_d on edges: faces along c and d, centre along the third; indices [0, n] along d.
        for (int e = 0; e < 3; ++e) {
          if (e == c)
            a[e] = axis(w[e], h, grid_.offset[e], false, 0, n[e] + 1);
          else if (e == d)
            a[e] = axis(w[e], h, grid_.offset[e], false, 0, n[e]);
          else
            a[e] = axis(w[e], h, grid_.offset[e], true, 0, n[e] + 1);
        }
        g[c][d] = trilinear(a, [&](int i, int j, int k) {
          const int ip[3] = {i + (d == 0), j + (d == 1), k + (d == 2)};
          return (u(ip[0], ip[1], ip[2]) - u(i, j, k)) / h;
        });
      }
    }
  }
  return g;
}

std::array<double, 3> TractionSampler::traction(const FluidState& s, const std::array<double, 3>& x,
                                                const std::array<double, 3>& nrm) const {
  const double p = pressure(s, x);
  const auto g = gradient(s, x);
  const double mu = settings_.rho * settings_.nu;
  std::array<double, 3> t{};
  for (int c = 0; c < 3; ++c) {
    double visc = 0.0;
    for (int d = 0; d < 3; ++d) visc += (g[c][d] + g[d][c]) * nrm[d];
    t[c] = -p * nrm[c] + mu * visc;
  }
  return t;
}

}  // namespace fsi::fluid
