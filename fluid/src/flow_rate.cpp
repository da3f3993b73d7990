#include "fluid/flow_rate.hpp"

#include "fluid/flux.hpp"
#include "fluid/operators.hpp"

namespace fsi::fluid {

FlowRateForcing::FlowRateForcing(const Grid& grid, const BoundaryConditions& bc, int flow_dir,
                                 double bulk_velocity)
    : grid_(grid), flow_dir_(flow_dir), bulk_(bulk_velocity) {
  for (int d = 0; d < 3; ++d) {
    if (d == flow_dir || bc.periodic(d)) continue;
    ++wall_dirs_;
    wall_dir_ = d;
  }
  if (wall_dirs_ == 1) {
    for (int side = 0; side < 2; ++side) {
      const BcKind k = bc.at(wall_dir_, side).kind;
      ghost_sign_[side] = (k == BcKind::Wall || k == BcKind::Inflow) ? -1.0 : 1.0;
    }
    const std::size_t n = std::size_t(grid.n_global[wall_dir_]);
    g_.assign(n, 1.0);
    c_.assign(n, 0.0);
    d_.assign(n, 0.0);
  }
}

double FlowRateForcing::apply(Field& u, double a, MPI_Comm comm, const Field* unit_response) {
  const double deficit = bulk_ - bulk_velocity(u, grid_, comm);
  if (a <= 0.0 || wall_dirs_ == 0) {
    add_constant(u, deficit);
    return deficit;
  }
  if (wall_dirs_ == 2) {
    const double mean = bulk_velocity(*unit_response, grid_, comm);
    const double f = deficit / mean;
    double* x = u.data();
    const double* g = unit_response->data();
    for (int k = 1; k <= u.nz(); ++k)
      for (int j = 1; j <= u.ny(); ++j) {
        const std::size_t row = u.index(0, j, k);
        for (int i = 1; i <= u.nx(); ++i) x[row + i] += f * g[row + i];
      }
    return f;
  }
  // Thomas algorithm for −r g_{j−1} + (1 + 2r) g_j − r g_{j+1} = 1, r = a/Δ², ghost rows folded in.
  const int n = grid_.n_global[wall_dir_];
  const double r = a / (grid_.spacing * grid_.spacing);
  auto diag = [&](int j) {
    double b = 1.0 + 2.0 * r;
    if (j == 0) b -= r * ghost_sign_[0];
    if (j == n - 1) b -= r * ghost_sign_[1];
    return b;
  };
  double b0 = diag(0);
  c_[0] = (n > 1 ? -r : 0.0) / b0;
  d_[0] = 1.0 / b0;
  for (int j = 1; j < n; ++j) {
    const double m = diag(j) + r * c_[j - 1];
    c_[j] = (j < n - 1 ? -r : 0.0) / m;
    d_[j] = (1.0 + r * d_[j - 1]) / m;
  }
  g_[n - 1] = d_[n - 1];
  for (int j = n - 2; j >= 0; --j) g_[j] = d_[j] - c_[j] * g_[j + 1];
  double mean = 0.0;
  for (int j = 0; j < n; ++j) mean += g_[j];
  mean /= n;
  const double f = deficit / mean;
  double* x = u.data();
  const int off = grid_.offset[wall_dir_];
  for (int k = 1; k <= u.nz(); ++k)
    for (int j = 1; j <= u.ny(); ++j) {
      const std::size_t row = u.index(0, j, k);
      for (int i = 1; i <= u.nx(); ++i) {
        const int idx[3] = {i, j, k};
        x[row + i] += f * g_[std::size_t(off + idx[wall_dir_] - 1)];
      }
    }
  return f;
}

}  // namespace fsi::fluid
