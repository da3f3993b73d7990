#pragma once
// The load a rigid body receives from the fluid: tractions per surface point integrated to the
// total force and the torque about a reference point.
#include <span>

#include "fsi/rigid/surface_points.hpp"

namespace fsi::rigid {

struct BodyLoad {
  Vec3 force{};   // N
  Vec3 torque{};  // N m, about the reference point
};

// F = Σ t_h A_h, M = Σ (X_h − c) × t_h A_h. `traction` holds 3 values (Pa) per point, interleaved;
// `position` the points' current positions (m).
BodyLoad integrate_load(std::span<const Vec3> position, std::span<const double> area,
                        std::span<const double> traction, const Vec3& reference_point);

}  // namespace fsi::rigid
