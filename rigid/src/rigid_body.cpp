#include "fsi/rigid/rigid_body.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "fsi/error.hpp"
#include "fsi/solid/geometry.hpp"

namespace fsi::rigid {

namespace {
Vec3 vec3(const config::Table& t, const std::string& key) {
  const auto v = t.reals(key);
  if (v.size() != 3) t.fail(key, "expected 3 numbers [x, y, z]");
  return {v[0], v[1], v[2]};
}
}  // namespace

RigidBody::RigidBody(const config::Table& t) {
  const solid::Geometry g = solid::geometry_from_tables(t.tables("shape"), t.real("spacing"));
  reference_ = sample_geometry(g, t.real("spacing"));
  ids_.resize(reference_.size());
  for (std::size_t k = 0; k < ids_.size(); ++k) ids_[k] = std::int64_t(k);
  current_.resize(reference_.size());
  motion_.kind = motion_kind(t.string("motion"));
  motion_.velocity = vec3(t, "motion_velocity");
  motion_.amplitude = vec3(t, "motion_amplitude");
  motion_.frequency = t.real("motion_frequency");
  motion_.phase = t.real("motion_phase");
  if (motion_.kind == Motion::Kind::Oscillating && motion_.frequency <= 0.0)
    t.fail("motion_frequency", "an oscillating motion needs a frequency > 0 Hz");
  const auto ref = t.reals("reference_point");
  if (ref.empty()) {
    Vec3 lo{}, hi{};
    g.bounds(lo, hi);
    for (int d = 0; d < 3; ++d) reference_point_[d] = 0.5 * (lo[d] + hi[d]);
  } else {
    reference_point_ = vec3(t, "reference_point");
  }
}

void RigidBody::positions(std::span<double> out) const {
  const Vec3 d = motion_.displacement(time_);
  for (std::size_t k = 0; k < marker_count(); ++k)
    for (int c = 0; c < 3; ++c) out[3 * k + c] = reference_.position[k][c] + d[c];
}

void RigidBody::velocities(std::span<double> out) const {
  const Vec3 v = motion_.velocity_at(time_);
  for (std::size_t k = 0; k < marker_count(); ++k)
    for (int c = 0; c < 3; ++c) out[3 * k + c] = v[c];
}

void RigidBody::normals(std::span<double> out) const {
  for (std::size_t k = 0; k < marker_count(); ++k)
    for (int c = 0; c < 3; ++c) out[3 * k + c] = reference_.normal[k][c];
}

void RigidBody::areas(std::span<double> out) const {
  for (std::size_t k = 0; k < marker_count(); ++k) out[k] = reference_.area[k];
}

const BodyLoad& RigidBody::apply_tractions(std::span<const double> traction) {
  if (traction.size() != 3 * marker_count())
    throw UserError("fsi-rigid received " + std::to_string(traction.size() / 3) + " tractions for " +
                    std::to_string(marker_count()) + " markers");
  const Vec3 d = motion_.displacement(time_);
  for (std::size_t k = 0; k < marker_count(); ++k)
    for (int c = 0; c < 3; ++c) current_[k][c] = reference_.position[k][c] + d[c];
  Vec3 c = reference_point_;
  for (int i = 0; i < 3; ++i) c[i] += d[i];
  load_ = integrate_load(current_, reference_.area, traction, c);
  return load_;
}

std::string RigidBody::serialize() const {
  char buf[512];
  std::snprintf(buf, sizeof buf, "rigid-body 1\n%.17g\n%.17g %.17g %.17g\n%.17g %.17g %.17g\n", time_,
                load_.force[0], load_.force[1], load_.force[2], load_.torque[0], load_.torque[1],
                load_.torque[2]);
  return buf;
}

void RigidBody::deserialize(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string tag;
  int version = 0;
  RigidBody copy = *this;
  in >> tag >> version >> copy.time_;
  for (int d = 0; d < 3; ++d) in >> copy.load_.force[d];
  for (int d = 0; d < 3; ++d) in >> copy.load_.torque[d];
  bool finite = std::isfinite(copy.time_);
  for (int d = 0; d < 3; ++d) finite = finite && std::isfinite(copy.load_.force[d]) && std::isfinite(copy.load_.torque[d]);
  if (tag != "rigid-body" || version != 1 || !in || !finite)
    throw UserError("'" + source + "' is not a valid fsi-rigid checkpoint (expected 'rigid-body 1', time, "
                    "force, torque; all finite)");
  *this = std::move(copy);
}

}  // namespace fsi::rigid
