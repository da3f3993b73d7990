#include "fluid/ibm_markers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "fsi/error.hpp"

namespace fsi::fluid {

void MarkerSet::resize(std::size_t n) {
  position.resize(n);
  velocity.resize(n);
  normal.resize(n);
  acceleration.resize(n);
  area.resize(n);
  id.resize(n);
  body.resize(n);
}

int MarkerSet::body_count() const {
  int m = 0;
  for (int b : body) m = std::max(m, b);
  return m + 1;
}

void MarkerSet::validate() const {
  const std::size_t n = size();
  auto fail = [](const std::string& what) { throw fsi::UserError("immersed-boundary markers: " + what); };
  if (velocity.size() != n || normal.size() != n || area.size() != n || id.size() != n)
    fail("position, velocity, normal, area and id must have the same length (" + std::to_string(n) + ")");
  if (!acceleration.empty() && acceleration.size() != n) fail("acceleration must be empty or one per marker");
  if (!body.empty() && body.size() != n) fail("body must be empty or one per marker");
  for (std::size_t h = 0; h < n; ++h) {
    const std::string at = " at marker " + std::to_string(h) + " (id " + std::to_string(id[h]) + ")";
    double nn = 0.0;
    for (int d = 0; d < 3; ++d) {
      if (!std::isfinite(position[h][d]) || !std::isfinite(velocity[h][d]) || !std::isfinite(normal[h][d]))
        fail("non-finite position, velocity or normal" + at);
      nn += normal[h][d] * normal[h][d];
    }
    if (std::abs(nn - 1.0) > 1e-6) fail("normal is not a unit vector (|n|² = " + std::to_string(nn) + ")" + at);
    if (!(area[h] > 0.0) || !std::isfinite(area[h])) fail("area must be > 0 m²" + at);
    if (!body.empty() && body[h] < 0) fail("body index must be >= 0" + at);
  }
}

MarkerSet sphere_markers(const Vec3& centre, double radius, double spacing, const Vec3& velocity,
                         int body, std::int64_t first_id) {
  if (!(radius > 0.0) || !(spacing > 0.0))
    throw fsi::UserError("sphere_markers: radius and spacing must be > 0 m");
  const double surface = 4.0 * std::numbers::pi * radius * radius;
  const std::size_t n = std::max<std::size_t>(4, std::size_t(std::lround(surface / (spacing * spacing))));
  MarkerSet m;
  m.resize(n);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t h = 0; h < n; ++h) {
    const double z = 1.0 - (2.0 * double(h) + 1.0) / double(n);  // equal-area bands
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double t = golden * double(h);
    m.normal[h] = {r * std::cos(t), r * std::sin(t), z};
    for (int d = 0; d < 3; ++d) m.position[h][d] = centre[d] + radius * m.normal[h][d];
    m.velocity[h] = velocity;
    m.acceleration[h] = {0.0, 0.0, 0.0};
    m.area[h] = surface / double(n);
    m.id[h] = first_id + std::int64_t(h);
    m.body[h] = body;
  }
  return m;
}

void append_markers(MarkerSet& a, const MarkerSet& b) {
  auto cat = [](auto& x, const auto& y) { x.insert(x.end(), y.begin(), y.end()); };
  const std::size_t na = a.size();
  cat(a.position, b.position);
  cat(a.velocity, b.velocity);
  cat(a.normal, b.normal);
  cat(a.area, b.area);
  cat(a.id, b.id);
  a.acceleration.resize(na);
  a.body.resize(na);
  a.acceleration.insert(a.acceleration.end(), b.acceleration.begin(), b.acceleration.end());
  a.acceleration.resize(a.size());
  for (std::size_t h = 0; h < b.size(); ++h) a.body.push_back(b.body_of(h));
}

}  // namespace fsi::fluid
