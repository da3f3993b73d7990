#include "fsi/solid/calibration.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>

#include "fsi/error.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

namespace {
// Monotone map of non-NaN doubles to unsigned integers (and back).
std::uint64_t key_of(double v) {
  const auto b = std::bit_cast<std::uint64_t>(v);
  return (b >> 63) ? ~b : (b | (1ull << 63));
}
double value_of(std::uint64_t k) { return std::bit_cast<double>((k >> 63) ? (k & ~(1ull << 63)) : ~k); }

std::int64_t count_above(std::span<const double> v, double s, MPI_Comm comm) {
  std::int64_t c = 0, g = 0;
  for (const double x : v) c += x > s ? 1 : 0;
  MPI_Allreduce(&c, &g, 1, MPI_INT64_T, MPI_SUM, comm);
  return g;
}
}  // namespace

double exceedance_quantile(std::span<const double> local, double p, MPI_Comm comm) {
  if (!(p >= 0.0 && p < 1.0))
    throw UserError("stretch calibration: the exceedance probability must be in [0, 1), got " + std::to_string(p));
  double mm[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (const double x : local) {
    if (std::isnan(x)) throw UserError("stretch calibration: a NaN in the sample");
    mm[0] = std::min(mm[0], x);
    mm[1] = std::min(mm[1], -x);
  }
  double g[2];
  MPI_Allreduce(mm, g, 2, MPI_DOUBLE, MPI_MIN, comm);
  const std::int64_t n_local = std::int64_t(local.size());
  std::int64_t n = 0;
  MPI_Allreduce(&n_local, &n, 1, MPI_INT64_T, MPI_SUM, comm);
  if (n == 0) throw UserError("stretch calibration: no intact bonds to sample");
  const auto k = std::int64_t(std::floor(p * double(n)));
  // Smallest key K with count(> K) <= k; it is the key of a sample value (the count drops there).
  std::uint64_t lo = key_of(g[0]), hi = key_of(-g[1]);
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (count_above(local, value_of(mid), comm) <= k)
      hi = mid;
    else
      lo = mid + 1;
  }
  return value_of(lo);
}

void intact_stretches(const SolidModel& m, std::vector<double>& out) {
  out.clear();
  out.reserve(m.bonds.size());
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    for (auto b = std::size_t(m.bonds.row[i]); b < std::size_t(m.bonds.row[i + 1]); ++b) {
      if (!(m.bonds.w[b] > 0.0f)) continue;
      const auto j = std::size_t(m.bonds.nbr[b]);
      const double dx = m.x[j] - m.x[i], dy = m.y[j] - m.y[i], dz = m.z[j] - m.z[i];
      const double L = m.stencil.length[m.bonds.off[b]];
      out.push_back(m.material.stretch(std::sqrt(dx * dx + dy * dy + dz * dz), L));
    }
}

double fracture_energy_for_stretch(const SolidParams& p, double horizon, double s0) {
  const double pi = 3.14159265358979323846, E = p.youngs_modulus, d = horizon;
  if (p.dimension == 3) return 6.0 * E * d * s0 * s0 / 5.0;
  return p.plane_strain ? 12.0 * E * d * s0 * s0 / (5.0 * pi) : 9.0 * E * d * s0 * s0 / (4.0 * pi);
}

Calibration calibrate_critical_stretch(SolidModel& m, double exceedance) {
  std::vector<double> s;
  intact_stretches(m, s);
  Calibration c;
  c.exceedance = exceedance;
  c.s0 = exceedance_quantile(s, exceedance, m.comm);
  const std::int64_t n = std::int64_t(s.size());
  MPI_Allreduce(&n, &c.bonds, 1, MPI_INT64_T, MPI_SUM, m.comm);
  if (!(c.s0 > 0.0))
    throw UserError("stretch calibration: s0 = " + std::to_string(c.s0) + " at exceedance " +
                    std::to_string(exceedance) +
                    " is not a tension (the medium is not loaded yet: calibrate after the elastic phase)");
  c.fracture_energy = fracture_energy_for_stretch(m.params, m.material.horizon, c.s0);
  m.material.s0 = c.s0;
  return c;
}

}  // namespace fsi::solid
