#pragma once
// Particles on a cubic lattice of spacing Δ_s filling a Geometry, and the bond stencil (the
// integer lattice offsets inside the horizon). Every rank builds the same global lattice; the
// decomposition then takes its block.
#include <array>
#include <cstdint>
#include <vector>

#include "fsi/solid/geometry.hpp"

namespace fsi::solid {

struct Lattice {
  double spacing = 0.0;
  int dimension = 3;
  Vec3 origin{};  // position of lattice index (0, 0, 0); particle at origin + Δ (i, j, k)
  std::array<int, 3> cells{};            // index range 0..cells[d]-1 per direction
  std::vector<std::array<int, 3>> index;  // integer coordinates per particle
  std::vector<double> x, y, z;           // reference positions (m)
  std::size_t size() const { return index.size(); }
  // Particle id at integer coordinates, or -1 (dense lookup; the cell list of the lattice).
  std::int64_t at(int i, int j, int k) const;
  std::vector<std::int64_t> lookup;  // cells[0]*cells[1]*cells[2]
};

// Cell centres of the geometry's bounding box that lie inside it; 2D: the plane z = 0.
// With `morton`, particles are numbered along the Morton (Z-order) curve of their indices.
Lattice make_lattice(const Geometry& geometry, double spacing, int dimension, bool morton);

// Bond offsets n (integers) with 0 < |n| <= m (1 + 1e-9), or <= m + 1/2 with partial volumes.
struct Stencil {
  std::vector<std::array<int, 3>> offset;
  std::vector<double> length;      // |n| Δ (m)
  std::vector<double> inv_length;  // 1/length
  std::vector<double> weight;      // partial-volume weight (1 without)
  std::size_t size() const { return offset.size(); }
};

// Partial-volume weight of a neighbour cell at distance r (Δ = spacing, δ = horizon): 1 inside
// δ - Δ/2, linear to 0 at δ + Δ/2 (the common 1D estimate, e.g. Seleson 2014, "PA-AC").
Stencil make_stencil(double spacing, double horizon_factor, int dimension, bool partial_volume);

}  // namespace fsi::solid
