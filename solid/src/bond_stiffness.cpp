#include "fsi/solid/bond_stiffness.hpp"

#include <cmath>

#include "fsi/solid/model.hpp"

namespace fsi::solid {

void apply_bond_stiffness(SolidModel& m, const std::array<double*, 3>& u, const std::array<double*, 3>& out) {
  double* arrays[3] = {u[0], u[1], u[2]};
  m.exchange.exchange(arrays);
  // Per stencil offset: a = n / √|ξ|, so that a bond's term is |ω| (a·(u_i − u_j)) a.
  const std::size_t ns = m.stencil.size();
  if (m.stiffness_dirs.size() != 3 * ns) {
    m.stiffness_dirs.resize(3 * ns);
    for (std::size_t o = 0; o < ns; ++o) {
      const double inv = m.stencil.inv_length[o], r = std::sqrt(inv) * inv * m.params.spacing;
      for (std::size_t c = 0; c < 3; ++c) m.stiffness_dirs[3 * o + c] = double(m.stencil.offset[o][c]) * r;
    }
  }
  const double* __restrict dir = m.stiffness_dirs.data();
  const std::size_t no = std::size_t(m.n_own);
  const double cV = m.material.c * m.volume;
  const double* __restrict ux = u[0];
  const double* __restrict uy = u[1];
  const double* __restrict uz = u[2];
  const std::int32_t* __restrict nbr = m.bonds.nbr.data();
  const std::uint16_t* __restrict off = m.bonds.off.data();
  const float* __restrict wb = m.bonds.w.data();
  for (std::size_t i = 0; i < no; ++i) {
    double ax = 0.0, ay = 0.0, az = 0.0;
    if (m.motion[i] == Motion::Free) {
      const double uxi = ux[i], uyi = uy[i], uzi = uz[i];
      const auto b0 = std::int64_t(m.bonds.row[i]), b1 = std::int64_t(m.bonds.row[i + 1]);
#pragma omp simd reduction(+ : ax, ay, az)
      for (std::int64_t b = b0; b < b1; ++b) {
        const std::int32_t j = nbr[b];
        const double* a = dir + 3 * std::size_t(off[b]);
        const double k = std::fabs(double(wb[b])) * (a[0] * (uxi - ux[j]) + a[1] * (uyi - uy[j]) + a[2] * (uzi - uz[j]));
        ax += k * a[0];
        ay += k * a[1];
        az += k * a[2];
      }
    }
    out[0][i] = cV * ax;
    out[1][i] = cV * ay;
    out[2][i] = cV * az;
  }
}

void diagonal_blocks(const SolidModel& m, std::vector<double>& a6) {
  const std::size_t no = std::size_t(m.n_own);
  a6.assign(6 * no, 0.0);
  const double cV = m.material.c * m.volume;
  const double h = m.params.spacing;
  for (std::size_t i = 0; i < no; ++i) {
    if (m.motion[i] != Motion::Free) continue;
    double* a = &a6[6 * i];  // xx yy zz xy xz yz
    for (auto b = std::size_t(m.bonds.row[i]); b < std::size_t(m.bonds.row[i + 1]); ++b) {
      const double w = std::fabs(double(m.bonds.w[b]));
      const auto o = m.bonds.off[b];
      const auto& d = m.stencil.offset[o];
      const double inv = m.stencil.inv_length[o];
      const double n[3] = {d[0] * inv * h, d[1] * inv * h, d[2] * inv * h};
      const double k = cV * w * inv;
      a[0] += k * n[0] * n[0];
      a[1] += k * n[1] * n[1];
      a[2] += k * n[2] * n[2];
      a[3] += k * n[0] * n[1];
      a[4] += k * n[0] * n[2];
      a[5] += k * n[1] * n[2];
    }
  }
}

void inverse_diagonal_blocks(const SolidModel& m, std::vector<double>& inv6) {
  diagonal_blocks(m, inv6);
  invert_blocks(inv6);
}

void invert_blocks(std::vector<double>& inv6) {
  const std::size_t no = inv6.size() / 6;
  for (std::size_t i = 0; i < no; ++i) {
    const double a[6] = {inv6[6 * i], inv6[6 * i + 1], inv6[6 * i + 2], inv6[6 * i + 3], inv6[6 * i + 4], inv6[6 * i + 5]};
    // Inverse of the symmetric 3×3 block by cofactors.
    const double c00 = a[1] * a[2] - a[5] * a[5], c01 = a[4] * a[5] - a[3] * a[2], c02 = a[3] * a[5] - a[4] * a[1];
    const double det = a[0] * c00 + a[3] * c01 + a[4] * c02;
    const double scale = a[0] + a[1] + a[2];
    double* r = &inv6[6 * i];
    if (!(std::fabs(det) > 1e-12 * scale * scale * scale)) {  // fixed, isolated or one-bond particle
      for (int c = 0; c < 6; ++c) r[c] = (c < 3 && a[c] > 0.0) ? 1.0 / a[c] : 0.0;
      continue;
    }
    const double id = 1.0 / det;
    r[0] = c00 * id;
    r[1] = (a[0] * a[2] - a[4] * a[4]) * id;
    r[2] = (a[0] * a[1] - a[3] * a[3]) * id;
    r[3] = c01 * id;
    r[4] = c02 * id;
    r[5] = (a[3] * a[4] - a[0] * a[5]) * id;
  }
}

double stiffness_row_sum(const SolidModel& m, std::size_t i) {
  double sum = 0.0;
  for (auto b = std::size_t(m.bonds.row[i]); b < std::size_t(m.bonds.row[i + 1]); ++b)
    sum += std::fabs(double(m.bonds.w[b])) * m.stencil.inv_length[m.bonds.off[b]];
  return m.material.c * m.volume * sum;
}

}  // namespace fsi::solid
