#include "fsi/solid/diagnostics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "fsi/solid/model.hpp"

namespace fsi::solid {

namespace {
template <class F>
void for_each_bond(const SolidModel& m, F&& f) {
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    for (auto b = std::size_t(m.bonds.row[i]); b < std::size_t(m.bonds.row[i + 1]); ++b) {
      const auto j = std::size_t(m.bonds.nbr[b]);
      const double dx = m.x[j] - m.x[i], dy = m.y[j] - m.y[i], dz = m.z[j] - m.z[i];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double L = m.stencil.length[m.bonds.off[b]];
      f(i, b, dx, dy, dz, r, (r - L) / L, L, std::fabs(double(m.bonds.w[b])));
    }
}
}  // namespace

Energies energies(const SolidModel& m) {
  double local[3] = {0.0, 0.0, m.fracture_energy_local};
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    local[0] += 0.5 * m.material.density * m.volume * (m.vx[i] * m.vx[i] + m.vy[i] * m.vy[i] + m.vz[i] * m.vz[i]);
  const double V2 = m.volume * m.volume;
  for_each_bond(m, [&](std::size_t, std::size_t, double, double, double, double, double s, double L, double w) {
    local[1] += 0.5 * m.material.energy(s, L, w) * V2;
  });
  double g[3];
  MPI_Allreduce(local, g, 3, MPI_DOUBLE, MPI_SUM, m.comm);
  return {g[0], g[1], g[2]};
}

StretchStats stretch_stats(const SolidModel& m) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0, sum2 = 0.0;
  std::int64_t cnt[2] = {0, 0};
  for_each_bond(m, [&](std::size_t, std::size_t, double, double, double, double, double s, double, double w) {
    if (w == 0.0) {
      ++cnt[1];
      return;
    }
    ++cnt[0];
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    sum += s;
    sum2 += s * s;
  });
  double mm[2] = {-lo, hi}, gm[2], ss[2] = {sum, sum2}, gs[2];
  std::int64_t gc[2];
  MPI_Allreduce(mm, gm, 2, MPI_DOUBLE, MPI_MAX, m.comm);
  MPI_Allreduce(ss, gs, 2, MPI_DOUBLE, MPI_SUM, m.comm);
  MPI_Allreduce(cnt, gc, 2, MPI_INT64_T, MPI_SUM, m.comm);
  StretchStats st;
  st.intact = gc[0];
  st.broken = gc[1];
  if (gc[0] > 0) {
    st.min = -gm[0];
    st.max = gm[1];
    st.mean = gs[0] / double(gc[0]);
    st.rms = std::sqrt(gs[1] / double(gc[0]));
  }
  return st;
}

void particle_stress(const SolidModel& m, std::vector<double>& sigma, std::vector<double>& max_principal) {
  const std::size_t n = std::size_t(m.n_own);
  sigma.assign(9 * n, 0.0);
  max_principal.assign(n, 0.0);
  const double V = m.volume;
  for_each_bond(m, [&](std::size_t i, std::size_t, double dx, double dy, double dz, double r, double s, double,
                       double w) {
    if (w == 0.0) return;
    const double f = 0.5 * m.material.force(s, w) * V / r;  // ½ |f| V / |ζ|
    const double d[3] = {dx, dy, dz};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) sigma[9 * i + std::size_t(3 * a + b)] += f * d[a] * d[b];
  });
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Matrix3d S;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) S(a, b) = sigma[9 * i + std::size_t(3 * a + b)];
    S = 0.5 * (S + S.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S, Eigen::EigenvaluesOnly);
    max_principal[i] = es.eigenvalues()(2);
  }
}

}  // namespace fsi::solid
