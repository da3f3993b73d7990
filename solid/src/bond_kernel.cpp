#include "fsi/solid/bond_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "fsi/solid/model.hpp"

namespace fsi::solid {

namespace {

struct RowSums {
  double ax = 0.0, ay = 0.0, az = 0.0, intact = 0.0, nb = 0.0, lw = 0.0;
};

// One row's bond sums. Store = false leaves the weights untouched (most steps break nothing, so
// writing every weight back only costs memory traffic); a row in which a bond breaks is run
// again with Store = true, by the same arithmetic, so its sums and weights are those of a
// single storing pass.
template <bool Break, bool Store>
inline RowSums bond_row(std::int64_t b0, std::int64_t b1, double xi, double yi, double zi,
                        const std::int32_t* __restrict nbr, const std::uint16_t* __restrict off,
                        float* __restrict wb, const double* __restrict len, const double* __restrict inv_len,
                        const double* __restrict x, const double* __restrict y, const double* __restrict z,
                        double s0) {
  double ax = 0.0, ay = 0.0, az = 0.0, intact = 0.0, nb = 0.0, lw = 0.0;
  // SIMD over the row: the lane order of the reduction is fixed by the row, which is the same
  // on every decomposition, so results stay decomposition-independent. The breaking check is
  // a select (no branch): keep = 0 for a breakable bond (w > 0) stretched beyond s0.
#pragma omp simd reduction(+ : ax, ay, az, intact, nb, lw)
  for (std::int64_t b = b0; b < b1; ++b) {
    const std::int32_t j = nbr[b];
    const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    const std::uint16_t o = off[b];
    const double L = len[o];
    const double s = (r - L) * inv_len[o];
    double w = double(wb[b]);
    if constexpr (Break) {
      const double keep = (w > 0.0 && s > s0) ? 0.0 : 1.0;
      nb += 1.0 - keep;
      lw += (1.0 - keep) * L * w;
      w *= keep;
      if constexpr (Store) wb[b] = float(w);
    }
    const double aw = std::fabs(w);
    const double coef = aw * s / r;
    ax += coef * dx;
    ay += coef * dy;
    az += coef * dz;
    intact += aw;
  }
  return {ax, ay, az, intact, nb, lw};
}

template <bool Break>
BondPass bond_loop(SolidModel& m, const std::int32_t* rows, std::int32_t n, double s_break) {
  const std::int64_t* __restrict row = m.bonds.row.data();
  const std::int32_t* __restrict nbr = m.bonds.nbr.data();
  const std::uint16_t* __restrict off = m.bonds.off.data();
  float* __restrict wb = m.bonds.w.data();
  const double* __restrict len = m.stencil.length.data();
  const double* __restrict inv_len = m.stencil.inv_length.data();
  const double* __restrict x = m.x.data();
  const double* __restrict y = m.y.data();
  const double* __restrict z = m.z.data();
  double* __restrict fx = m.fx.data();
  double* __restrict fy = m.fy.data();
  double* __restrict fz = m.fz.data();
  double* __restrict damage = m.damage.data();
  const double* __restrict wtot = m.weight_total.data();
  const double cV = m.material.c * m.volume;
  const double s0 = s_break;
  std::int64_t broken = 0;
  double broken_lw = 0.0;  // Σ |ξ| |ω| of the bonds broken now
  for (std::int32_t k = 0; k < n; ++k) {
    const std::int32_t i = rows ? rows[k] : k;
    const double xi = x[i], yi = y[i], zi = z[i];
    const std::int64_t b0 = row[i], b1 = row[i + 1];
    RowSums r = bond_row<Break, false>(b0, b1, xi, yi, zi, nbr, off, wb, len, inv_len, x, y, z, s0);
    if (Break && r.nb > 0.0)
      r = bond_row<Break, true>(b0, b1, xi, yi, zi, nbr, off, wb, len, inv_len, x, y, z, s0);
    fx[i] = cV * r.ax;
    fy[i] = cV * r.ay;
    fz[i] = cV * r.az;
    damage[i] = wtot[i] > 0.0 ? 1.0 - r.intact / wtot[i] : 0.0;
    broken += std::int64_t(r.nb);
    broken_lw += r.lw;
  }
  BondPass pass;
  pass.newly_broken = broken;
  pass.fracture_energy = 0.25 * m.material.c * m.material.s0 * m.material.s0 * m.volume * m.volume * broken_lw;
  return pass;
}

}  // namespace

namespace {
BondPass finish_pass(SolidModel& m, const BondPass& pass) {
  m.broken_bonds += pass.newly_broken;
  m.fracture_energy_local += pass.fracture_energy;
  if (pass.newly_broken > 0) ++m.bond_epoch;
  return pass;
}
}  // namespace

BondPass compute_bond_forces(SolidModel& m, bool breaking) {
  const double s0 = m.material.s0;
  return finish_pass(m, breaking ? bond_loop<true>(m, nullptr, m.n_own, s0) : bond_loop<false>(m, nullptr, m.n_own, s0));
}

BondPass compute_bond_forces(SolidModel& m, bool breaking, std::span<const std::int32_t> rows) {
  const auto n = std::int32_t(rows.size());
  if (n == 0) return {};
  const double s0 = m.material.s0;
  return finish_pass(m, breaking ? bond_loop<true>(m, rows.data(), n, s0) : bond_loop<false>(m, rows.data(), n, s0));
}

BondPass compute_bond_forces_breaking_above(SolidModel& m, double s_break) {
  return finish_pass(m, bond_loop<true>(m, nullptr, m.n_own, std::max(s_break, m.material.s0)));
}

double max_breakable_stretch(const SolidModel& m) {
  double smax = -1.0;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    for (auto b = std::size_t(m.bonds.row[i]); b < std::size_t(m.bonds.row[i + 1]); ++b) {
      if (!(m.bonds.w[b] > 0.0f)) continue;
      const auto j = std::size_t(m.bonds.nbr[b]);
      const double dx = m.x[j] - m.x[i], dy = m.y[j] - m.y[i], dz = m.z[j] - m.z[i];
      const std::uint16_t o = m.bonds.off[b];
      smax = std::max(smax, (std::sqrt(dx * dx + dy * dy + dz * dz) - m.stencil.length[o]) * m.stencil.inv_length[o]);
    }
  double g = 0.0;
  MPI_Allreduce(&smax, &g, 1, MPI_DOUBLE, MPI_MAX, m.comm);
  return g;
}

BondPass compute_bond_forces(SolidModel& m) { return compute_bond_forces(m, m.params.breaking); }

}  // namespace fsi::solid
