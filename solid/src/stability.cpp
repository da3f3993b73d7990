#include "fsi/solid/stability.hpp"

#include <cmath>
#include <vector>

#include "fsi/solid/model.hpp"

namespace fsi::solid {

double linear_stability_dt(SolidModel& m, int iterations) {
  const auto nl = std::size_t(m.n_local), no = std::size_t(m.n_own);
  std::vector<double> u[3], f[3];
  for (int c = 0; c < 3; ++c) {
    u[c].assign(nl, 0.0);
    f[c].assign(no, 0.0);
  }
  // Deterministic start with high-frequency content (checkerboard + a per-id hash).
  for (std::size_t i = 0; i < no; ++i) {
    const auto g = std::uint64_t(m.gid[i]);
    const auto& n = m.lattice.index[std::size_t(g)];
    const double sign = ((n[0] + n[1] + n[2]) % 2) ? 1.0 : -1.0;
    for (int c = 0; c < 3; ++c)
      u[c][i] = m.motion[i] == Motion::Free ? sign * (1.0 + 0.1 * double((g * 2654435761ULL + std::uint64_t(c)) % 97) / 97.0) : 0.0;
  }
  double lambda = 0.0;
  const double scale = m.material.c * m.volume / m.material.density;
  for (int it = 0; it < iterations; ++it) {
    double* arrays[3] = {u[0].data(), u[1].data(), u[2].data()};
    m.exchange.exchange(arrays);
    for (std::size_t i = 0; i < no; ++i) {
      double a[3] = {0.0, 0.0, 0.0};
      if (m.motion[i] == Motion::Free)
        for (auto b = std::size_t(m.bonds.row[i]); b < std::size_t(m.bonds.row[i + 1]); ++b) {
          const float w = m.bonds.w[b];
          if (w == 0.0f) continue;
          const auto j = std::size_t(m.bonds.nbr[b]);
          const auto& d = m.stencil.offset[m.bonds.off[b]];
          const double inv = m.stencil.inv_length[m.bonds.off[b]];
          const double n[3] = {d[0] * inv * m.params.spacing, d[1] * inv * m.params.spacing,
                               d[2] * inv * m.params.spacing};
          const double proj = n[0] * (u[0][j] - u[0][i]) + n[1] * (u[1][j] - u[1][i]) + n[2] * (u[2][j] - u[2][i]);
          const double k = std::fabs(double(w)) * inv * proj;
          for (int c = 0; c < 3; ++c) a[c] -= k * n[c];
        }
      for (int c = 0; c < 3; ++c) f[c][i] = scale * a[c];
    }
    double loc[2] = {0.0, 0.0}, glob[2];
    for (std::size_t i = 0; i < no; ++i)
      for (int c = 0; c < 3; ++c) {
        loc[0] += u[c][i] * f[c][i];
        loc[1] += f[c][i] * f[c][i];
      }
    MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_SUM, m.comm);
    double uu_loc = 0.0, uu;
    for (std::size_t i = 0; i < no; ++i)
      for (int c = 0; c < 3; ++c) uu_loc += u[c][i] * u[c][i];
    MPI_Allreduce(&uu_loc, &uu, 1, MPI_DOUBLE, MPI_SUM, m.comm);
    lambda = glob[0] / uu;  // Rayleigh quotient
    const double norm = std::sqrt(glob[1]);
    if (!(norm > 0.0)) break;
    for (std::size_t i = 0; i < no; ++i)
      for (int c = 0; c < 3; ++c) u[c][i] = f[c][i] / norm;
  }
  return 2.0 / std::sqrt(lambda);
}

}  // namespace fsi::solid
