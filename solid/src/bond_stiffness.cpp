#include "fsi/solid/bond_stiffness.hpp"

#include <cmath>

#include "fsi/solid/model.hpp"

namespace fsi::solid {

void apply_bond_stiffness(SolidModel& m, const std::array<double*, 3>& u, const std::array<double*, 3>& out) {
  double* arrays[3] = {u[0], u[1], u[2]};
  m.exchange.exchange(arrays);
  const std::size_t no = std::size_t(m.n_own);
  const double cV = m.material.c * m.volume;
  const double h = m.params.spacing;
  const double* __restrict ux = u[0];
  const double* __restrict uy = u[1];
  const double* __restrict uz = u[2];
  for (std::size_t i = 0; i < no; ++i) {
    double ax = 0.0, ay = 0.0, az = 0.0;
    if (m.motion[i] == Motion::Free) {
      const double uxi = ux[i], uyi = uy[i], uzi = uz[i];
      const auto b0 = std::size_t(m.bonds.row[i]), b1 = std::size_t(m.bonds.row[i + 1]);
      for (std::size_t b = b0; b < b1; ++b) {
        const double w = std::fabs(double(m.bonds.w[b]));
        const auto j = std::size_t(m.bonds.nbr[b]);
        const auto o = m.bonds.off[b];
        const auto& d = m.stencil.offset[o];
        const double inv = m.stencil.inv_length[o];
        const double nx = d[0] * inv * h, ny = d[1] * inv * h, nz = d[2] * inv * h;
        const double proj = nx * (uxi - ux[j]) + ny * (uyi - uy[j]) + nz * (uzi - uz[j]);
        const double k = w * inv * proj;
        ax += k * nx;
        ay += k * ny;
        az += k * nz;
      }
    }
    out[0][i] = cV * ax;
    out[1][i] = cV * ay;
    out[2][i] = cV * az;
  }
}

void inverse_diagonal_blocks(const SolidModel& m, std::vector<double>& inv6) {
  const std::size_t no = std::size_t(m.n_own);
  inv6.assign(6 * no, 0.0);
  const double cV = m.material.c * m.volume;
  const double h = m.params.spacing;
  for (std::size_t i = 0; i < no; ++i) {
    if (m.motion[i] != Motion::Free) continue;
    double a[6] = {0, 0, 0, 0, 0, 0};  // xx yy zz xy xz yz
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
    // Inverse of the symmetric 3×3 block by cofactors.
    const double c00 = a[1] * a[2] - a[5] * a[5], c01 = a[4] * a[5] - a[3] * a[2], c02 = a[3] * a[5] - a[4] * a[1];
    const double det = a[0] * c00 + a[3] * c01 + a[4] * c02;
    const double scale = a[0] + a[1] + a[2];
    if (!(std::fabs(det) > 1e-12 * scale * scale * scale)) {  // isolated / one-bond particle
      for (int c = 0; c < 3; ++c) inv6[6 * i + std::size_t(c)] = a[c] > 0.0 ? 1.0 / a[c] : 0.0;
      continue;
    }
    const double id = 1.0 / det;
    double* r = &inv6[6 * i];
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
