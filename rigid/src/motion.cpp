#include "fsi/rigid/motion.hpp"

#include <cmath>
#include <numbers>

#include "fsi/error.hpp"

namespace fsi::rigid {

Vec3 Motion::displacement(double t) const {
  switch (kind) {
    case Kind::Fixed: return {0.0, 0.0, 0.0};
    case Kind::Translating: return {velocity[0] * t, velocity[1] * t, velocity[2] * t};
    case Kind::Oscillating: {
      const double s = std::sin(2.0 * std::numbers::pi * frequency * t + phase);
      return {amplitude[0] * s, amplitude[1] * s, amplitude[2] * s};
    }
  }
  return {};
}

Vec3 Motion::velocity_at(double t) const {
  switch (kind) {
    case Kind::Fixed: return {0.0, 0.0, 0.0};
    case Kind::Translating: return velocity;
    case Kind::Oscillating: {
      const double w = 2.0 * std::numbers::pi * frequency, c = w * std::cos(w * t + phase);
      return {amplitude[0] * c, amplitude[1] * c, amplitude[2] * c};
    }
  }
  return {};
}

Vec3 Motion::acceleration(double t) const {
  if (kind != Kind::Oscillating) return {0.0, 0.0, 0.0};
  const double w = 2.0 * std::numbers::pi * frequency, s = -w * w * std::sin(w * t + phase);
  return {amplitude[0] * s, amplitude[1] * s, amplitude[2] * s};
}

Motion::Kind motion_kind(const std::string& name) {
  if (name == "fixed") return Motion::Kind::Fixed;
  if (name == "translating") return Motion::Kind::Translating;
  if (name == "oscillating") return Motion::Kind::Oscillating;
  throw UserError("unknown rigid motion '" + name + "' (fixed, translating, oscillating)");
}

}  // namespace fsi::rigid
