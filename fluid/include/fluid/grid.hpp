#pragma once
// The uniform staggered grid (Δx = Δy = Δz) and this rank's block of it.
#include <array>

namespace fsi::fluid {

struct Grid {
  std::array<int, 3> n_global{};   // cells per direction
  std::array<double, 3> length{};  // domain size, m
  double spacing = 0.0;            // Δ, m
  std::array<int, 3> n_local{};    // cells of this block
  std::array<int, 3> offset{};     // global index of this block's first cell (0-based)
  std::array<bool, 3> at_lo{};     // block touches the global low boundary in direction d
  std::array<bool, 3> at_hi{};

  long long cells_global() const {
    return (long long)n_global[0] * n_global[1] * n_global[2];
  }
  double cell_volume() const { return spacing * spacing * spacing; }
  // Coordinates of local index i (1-based interior) in direction d: cell centre and face.
  double centre(int d, int i) const { return (offset[d] + i - 0.5) * spacing; }
  double face(int d, int i) const { return (offset[d] + i) * spacing; }
};

}  // namespace fsi::fluid
