#pragma once
// The regularised delta of Roma, Peskin & Berger (1999) on this rank's block of the staggered grid
// (DESIGN.md §4): φ(r) per direction, r = distance/Δ, δ(x) = φ(rx) φ(ry) φ(rz)/Δ³, support
// 3 points per direction. A DeltaStencil holds, for one point X and one staggered location
// (cell centre, or the faces of one velocity component), the 3 local indices and weights per
// direction; points another rank owns, or outside a non-periodic domain, have index −1.
// Interpolation and spreading read/write interior points only, so every grid point is touched
// by exactly one rank: a point whose support spans ranks gets its interpolated value as the sum
// of the ranks' partial sums (ibm_shared_sum.hpp) and nothing has to be sent back from halos.
#include <array>
#include <cmath>

#include "fluid/field.hpp"
#include "fluid/grid.hpp"

namespace fsi::fluid {

// Roma et al. 3-point kernel φ(r), r in grid spacings.
inline double roma_phi(double r) {
  const double a = std::abs(r);
  if (a <= 0.5) return (1.0 + std::sqrt(1.0 - 3.0 * a * a)) / 3.0;
  if (a <= 1.5) {
    const double b = 1.0 - a;
    return (5.0 - 3.0 * a - std::sqrt(std::max(0.0, 1.0 - 3.0 * b * b))) / 6.0;
  }
  return 0.0;
}

// Where a quantity lives: at cell centres (staggered = -1) or on the faces of velocity
// component c (staggered = c: face along c, centre along the other two).
struct DeltaStencil {
  std::array<std::array<int, 3>, 3> index{};     // [direction][point] local index or −1
  std::array<std::array<double, 3>, 3> weight{};  // [direction][point] φ(r)
  bool touches = false;  // at least one point of the support is this rank's

  // Σ f(x) φφφ over the points this rank owns (the partial interpolation Σ f δ Δ³).
  double interpolate(const Field& f) const {
    double s = 0.0;
    for_each_point([&](int i, int j, int k, double w) { s += f(i, j, k) * w; });
    return s;
  }
  // f(x) += value φφφ at the points this rank owns.
  void spread(Field& f, double value) const {
    for_each_point([&](int i, int j, int k, double w) { f(i, j, k) += value * w; });
  }
  // visit(i, j, k, φφφ) for each point of the support this rank owns.
  template <class Visit>
  void for_each_point(Visit&& visit) const {
    for (int c = 0; c < 3; ++c) {
      const int k = index[2][c];
      if (k < 0) continue;
      for (int b = 0; b < 3; ++b) {
        const int j = index[1][b];
        if (j < 0) continue;
        const double wjk = weight[2][c] * weight[1][b];
        for (int a = 0; a < 3; ++a)
          if (index[0][a] >= 0) visit(index[0][a], j, k, weight[0][a] * wjk);
      }
    }
  }
};

// One direction d of a stencil: the 3 local indices (−1: another rank's, or outside) and weights
// for the coordinate x (m) along d of a quantity on the faces normal to d (`face`) or at cell
// centres; any = some point is this rank's. Stencils of points that share coordinates (the normal
// probe's 2×2×2 points) share their triples.
struct DeltaTriple {
  std::array<int, 3> index{};
  std::array<double, 3> weight{};
  bool any = false;
};
DeltaTriple delta_triple(const Grid& grid, bool periodic, double x, int d, bool face);
DeltaStencil delta_stencil(const DeltaTriple& x, const DeltaTriple& y, const DeltaTriple& z);

// The stencil of point x (m, any periodic image) for a quantity at `staggered` (−1 = centre,
// 0..2 = faces of that component). Periodic directions wrap.
DeltaStencil delta_stencil(const Grid& grid, const std::array<bool, 3>& periodic,
                           const std::array<double, 3>& x, int staggered);

}  // namespace fsi::fluid
