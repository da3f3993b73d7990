#pragma once
// An independent, deliberately plain implementation of (alpha + beta L) on a global array with
// the ghost rules documented in fluid/poisson.hpp, used to check the FFT solver's residual.
#include <array>
#include <cstddef>
#include <vector>

#include "fluid/poisson.hpp"

namespace fsi::fluid::test {

struct GlobalGrid {
  std::array<int, 3> n{};
  std::array<AxisBc, 3> bc{};
  std::size_t size() const { return std::size_t(n[0]) * n[1] * n[2]; }
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * k);
  }
  // Index range of unknowns along axis a: [0, last): face Dirichlet-Dirichlet drops index n-1.
  int unknowns(int a) const {
    const AxisBc& b = bc[std::size_t(a)];
    return (b.location == Location::Face && b.lower == Bc::Dirichlet && b.upper == Bc::Dirichlet)
               ? n[std::size_t(a)] - 1
               : n[std::size_t(a)];
  }
  bool is_unknown(int i, int j, int k) const {
    return i < unknowns(0) && j < unknowns(1) && k < unknowns(2);
  }
};

// Value of phi at index `idx` (possibly a ghost, -1 or n) along axis a of point p.
inline double ghost_value(const GlobalGrid& g, const std::vector<double>& phi, std::array<int, 3> p,
                          int a) {
  const int n = g.n[std::size_t(a)];
  const AxisBc& b = g.bc[std::size_t(a)];
  int& x = p[std::size_t(a)];
  double sign = 1.0;
  if (b.lower == Bc::Periodic) {
    x = (x + n) % n;
  } else if (b.location == Location::Cell) {
    if (x < 0) {
      x = 0;
      sign = b.lower == Bc::Neumann ? 1.0 : -1.0;
    }
    if (x >= n) {
      x = n - 1;
      sign = b.upper == Bc::Neumann ? 1.0 : -1.0;
    }
  } else {
    // Face i sits at (i + 1) Δ: index -1 is the low boundary face (Dirichlet 0).
    if (x < 0) return 0.0;
    if (b.upper == Bc::Dirichlet && x >= n - 1) return 0.0;  // face n: boundary
    if (b.upper == Bc::Neumann && x >= n) x = n - 2;         // mirror about face n
  }
  return sign * phi[g.index(p[0], p[1], p[2])];
}

inline std::vector<double> apply(const GlobalGrid& g, const std::vector<double>& phi, double alpha,
                                 double beta, double spacing) {
  std::vector<double> out(g.size(), 0.0);
  const double b = beta / (spacing * spacing);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        if (!g.is_unknown(i, j, k)) continue;
        const double c = phi[g.index(i, j, k)];
        double lap = 0.0;
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> lo{i, j, k}, hi{i, j, k};
          --lo[std::size_t(a)];
          ++hi[std::size_t(a)];
          lap += ghost_value(g, phi, lo, a) - 2.0 * c + ghost_value(g, phi, hi, a);
        }
        out[g.index(i, j, k)] = alpha * c + b * lap;
      }
  return out;
}

}  // namespace fsi::fluid::test
