#pragma once
// Results of the porous medium (DESIGN.md §4 "Scene diagnostics"), collective over the model's
// communicator:
//   porosity φ(t) = 1 − V_solid_in_box(t)/V_box over the medium's original box, V_solid_in_box =
//     (particles whose current position lies in the box) × Δ_s³. At t = 0 with the lattice
//     aligned to the box this is exactly the generator's achieved porosity (porous_medium.hpp).
//   mean damage over the medium's particles (reference position in the box),
//   broken bonds (directed bonds, both halves of a pair, as SolidModel::broken_bonds counts).
// Removal hook: particles with alive[i] == 0 (owned index) count as gone from the box — the
// fragment-removal code keeps such a mask and passes it here (nullptr: all particles alive).
#include <cstdint>
#include <vector>

#include "fsi/config.hpp"
#include "fsi/solid/geometry.hpp"

namespace fsi::solid {

class SolidModel;

struct MediumBox {
  Vec3 min{}, max{};
  bool valid() const { return max[0] > min[0] && max[1] > min[1] && max[2] > min[2]; }
  double volume() const { return (max[0] - min[0]) * (max[1] - min[1]) * (max[2] - min[2]); }
  bool contains(double x, double y, double z) const {
    return x >= min[0] && x <= max[0] && y >= min[1] && y <= max[1] && z >= min[2] && z <= max[2];
  }
};

// solid.medium_min/medium_max when given, else the first porous shape's box, else invalid
// (then the medium metrics are not reported). Throws UserError for a half-given or empty box.
MediumBox medium_box(const config::Scene& scene, const Geometry& geometry);

struct MediumMetrics {
  double porosity = 0.0;
  std::int64_t particles_in_box = 0;
  double mean_damage = 0.0;
  std::int64_t broken_bonds = 0;
};

MediumMetrics medium_metrics(const SolidModel& m, const MediumBox& box,
                             const std::vector<std::uint8_t>* alive = nullptr);

}  // namespace fsi::solid
