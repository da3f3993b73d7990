#include "fsi/solid/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fsi/error.hpp"

namespace fsi::solid {

namespace {
std::uint64_t spread_bits(std::uint64_t v) {  // 21 bits -> every third bit
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
std::uint64_t morton(const std::array<int, 3>& n) {
  return spread_bits(std::uint64_t(n[0])) | spread_bits(std::uint64_t(n[1])) << 1 |
         spread_bits(std::uint64_t(n[2])) << 2;
}
}  // namespace

std::int64_t Lattice::at(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= cells[0] || j >= cells[1] || k >= cells[2]) return -1;
  return lookup[(std::size_t(k) * std::size_t(cells[1]) + std::size_t(j)) * std::size_t(cells[0]) +
                std::size_t(i)];
}

Lattice make_lattice(const Geometry& geometry, double spacing, int dimension, bool morton_order) {
  Lattice L;
  L.spacing = spacing;
  L.dimension = dimension;
  Vec3 lo, hi;
  geometry.bounds(lo, hi);
  for (int d = 0; d < 3; ++d) {
    if (dimension == 2 && d == 2) {
      L.cells[d] = 1;
      L.origin[d] = 0.0;
      continue;
    }
    const double n = std::ceil((hi[d] - lo[d]) / spacing - 1e-9);
    if (!(n >= 1.0) || n > 2.0e6) throw UserError("solid: geometry extent / spacing is not a usable lattice size");
    L.cells[d] = int(n);
    L.origin[d] = lo[d] + 0.5 * spacing;
  }
  const std::size_t ncell = std::size_t(L.cells[0]) * std::size_t(L.cells[1]) * std::size_t(L.cells[2]);
  if (ncell > 500'000'000) throw UserError("solid: lattice bounding box too large (> 5e8 cells)");
  for (int k = 0; k < L.cells[2]; ++k)
    for (int j = 0; j < L.cells[1]; ++j)
      for (int i = 0; i < L.cells[0]; ++i) {
        const Vec3 p{L.origin[0] + spacing * i, L.origin[1] + spacing * j, L.origin[2] + spacing * k};
        if (geometry.contains(p)) L.index.push_back({i, j, k});
      }
  if (L.index.empty()) throw UserError("solid: the geometry contains no lattice point (spacing too large?)");
  if (morton_order) {
    std::vector<std::uint64_t> key(L.index.size());
    for (std::size_t p = 0; p < key.size(); ++p) key[p] = morton(L.index[p]);
    std::vector<std::size_t> perm(key.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::sort(perm.begin(), perm.end(), [&](auto a, auto b) { return key[a] < key[b]; });
    std::vector<std::array<int, 3>> sorted(perm.size());
    for (std::size_t p = 0; p < perm.size(); ++p) sorted[p] = L.index[perm[p]];
    L.index.swap(sorted);
  }
  L.lookup.assign(ncell, -1);
  L.x.resize(L.size());
  L.y.resize(L.size());
  L.z.resize(L.size());
  for (std::size_t p = 0; p < L.size(); ++p) {
    const auto& n = L.index[p];
    L.lookup[(std::size_t(n[2]) * std::size_t(L.cells[1]) + std::size_t(n[1])) * std::size_t(L.cells[0]) +
             std::size_t(n[0])] = std::int64_t(p);
    L.x[p] = L.origin[0] + spacing * n[0];
    L.y[p] = L.origin[1] + spacing * n[1];
    L.z[p] = L.origin[2] + spacing * n[2];
  }
  return L;
}

Stencil make_stencil(double spacing, double m, int dimension, bool partial_volume) {
  Stencil s;
  const double reach = partial_volume ? m + 0.5 : m;
  const double reach2 = reach * reach * (1.0 + 1e-9);  // neighbours at exactly mΔ are inside
  const int n = int(std::floor(reach + 1e-9));
  const int nz = dimension == 2 ? 0 : n;
  for (int k = -nz; k <= nz; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const double r2 = double(i * i + j * j + k * k);
        if (r2 == 0.0 || r2 > reach2) continue;
        const double r = std::sqrt(r2);
        double w = 1.0;
        if (partial_volume) w = std::clamp(m + 0.5 - r, 0.0, 1.0);
        if (w <= 0.0) continue;
        s.offset.push_back({i, j, k});
        s.length.push_back(r * spacing);
        s.inv_length.push_back(1.0 / (r * spacing));
        s.weight.push_back(w);
      }
  if (s.size() > 65535) throw UserError("solid: horizon_factor too large (more than 65535 bond offsets)");
  return s;
}

}  // namespace fsi::solid
