#include "fsi/solid/surface_correction.hpp"

#include <cmath>

namespace fsi::solid {

std::vector<double> surface_correction_factors(const Lattice& L, const Stencil& s,
                                               std::span<const std::int64_t> gids) {
  // Only the lattice sum Σ ω n_k⁴ |ξ| matters (c, ε, V cancel in the ratio).
  std::array<double, 3> full{};
  std::vector<std::array<double, 3>> term(s.size());
  for (std::size_t o = 0; o < s.size(); ++o)
    for (int k = 0; k < 3; ++k) {
      const double nk = s.offset[o][k] * s.inv_length[o] * L.spacing;
      term[o][k] = s.weight[o] * nk * nk * nk * nk * s.length[o];
      full[k] += term[o][k];
    }
  std::vector<double> g(3 * gids.size(), 1.0);
  for (std::size_t p = 0; p < gids.size(); ++p) {
    const auto& n = L.index[std::size_t(gids[p])];
    std::array<double, 3> sum{};
    for (std::size_t o = 0; o < s.size(); ++o) {
      const auto& d = s.offset[o];
      if (L.at(n[0] + d[0], n[1] + d[1], n[2] + d[2]) < 0) continue;
      for (int k = 0; k < 3; ++k) sum[k] += term[o][k];
    }
    for (int k = 0; k < 3; ++k)
      if (full[k] > 0.0 && sum[k] > 0.0) g[3 * p + std::size_t(k)] = full[k] / sum[k];
  }
  return g;
}

double bond_correction(const std::vector<double>& g, std::size_t i, std::size_t j,
                       const std::array<int, 3>& d) {
  const double len = std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
  double sum = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double nk = d[k] / len;
    const double gk = 0.5 * (g[3 * i + k] + g[3 * j + k]);
    sum += (nk / gk) * (nk / gk);
  }
  return 1.0 / std::sqrt(sum);
}

}  // namespace fsi::solid
