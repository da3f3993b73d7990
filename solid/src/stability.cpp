#include "fsi/solid/stability.hpp"

#include <cmath>
#include <cstdint>

#include "fsi/solid/bond_stiffness.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

double bond_operator_lambda_max(SolidModel& m, std::array<std::vector<double>, 3>& mode, int iterations,
                                bool warm) {
  const auto nl = std::size_t(m.n_local), no = std::size_t(m.n_own);
  std::array<std::vector<double>, 3>& u = mode;
  if (!warm || u[0].size() != nl) {
    for (int c = 0; c < 3; ++c) u[std::size_t(c)].assign(nl, 0.0);
    for (std::size_t i = 0; i < no; ++i) {
      const auto g = std::uint64_t(m.gid[i]);
      const auto& n = m.lattice.index[std::size_t(g)];
      const double sign = ((n[0] + n[1] + n[2]) % 2) ? 1.0 : -1.0;
      for (std::size_t c = 0; c < 3; ++c)
        u[c][i] = sign * (1.0 + 0.1 * double((g * 2654435761ULL + c) % 97) / 97.0);
    }
  }
  for (std::size_t i = 0; i < no; ++i)
    if (m.motion[i] != Motion::Free)
      for (std::size_t c = 0; c < 3; ++c) u[c][i] = 0.0;
  std::array<std::vector<double>, 3> f;
  for (auto& v : f) v.assign(no, 0.0);
  const double inv_rho = 1.0 / m.material.density;
  double lambda = 0.0;
  for (int it = 0; it < iterations; ++it) {
    apply_bond_stiffness(m, {u[0].data(), u[1].data(), u[2].data()}, {f[0].data(), f[1].data(), f[2].data()});
    double loc[3] = {0.0, 0.0, 0.0}, glob[3];
    for (std::size_t i = 0; i < no; ++i)
      for (std::size_t c = 0; c < 3; ++c) {
        loc[0] += u[c][i] * f[c][i];
        loc[1] += f[c][i] * f[c][i];
        loc[2] += u[c][i] * u[c][i];
      }
    MPI_Allreduce(loc, glob, 3, MPI_DOUBLE, MPI_SUM, m.comm);
    if (!(glob[2] > 0.0) || !(glob[1] > 0.0)) break;  // no free particle / no bond
    lambda = inv_rho * glob[0] / glob[2];  // Rayleigh quotient of K/ρ
    const double inv_norm = 1.0 / std::sqrt(glob[1]);
    for (std::size_t i = 0; i < no; ++i)
      for (std::size_t c = 0; c < 3; ++c) u[c][i] = f[c][i] * inv_norm;
  }
  return lambda;
}

double linear_stability_dt(SolidModel& m, int iterations) {
  std::array<std::vector<double>, 3> mode;
  return 2.0 / std::sqrt(bond_operator_lambda_max(m, mode, iterations, false));
}

double round_down_20_bits(double dt) {
  int e = 0;
  const double frac = std::frexp(dt, &e);  // dt = frac 2^e, frac in [0.5, 1)
  return std::ldexp(std::floor(std::ldexp(frac, 20)), e - 20);
}

}  // namespace fsi::solid
