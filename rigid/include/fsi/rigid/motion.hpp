#pragma once
// Prescribed rigid-body motion: the displacement of every point of the body from its reference
// position, as a function of time. Rotation is not prescribed (translation only).
#include <string>

#include "fsi/rigid/surface_points.hpp"

namespace fsi::rigid {

struct Motion {
  enum class Kind { Fixed, Translating, Oscillating };
  Kind kind = Kind::Fixed;
  Vec3 velocity{};   // m/s, translating: d(t) = velocity · t
  Vec3 amplitude{};  // m, oscillating: d(t) = amplitude · sin(2π f t + phase)
  double frequency = 0.0;  // Hz
  double phase = 0.0;      // rad

  Vec3 displacement(double t) const;  // m
  Vec3 velocity_at(double t) const;   // m/s
  Vec3 acceleration(double t) const;  // m/s^2
};

Motion::Kind motion_kind(const std::string& name);  // "fixed" | "translating" | "oscillating"

}  // namespace fsi::rigid
