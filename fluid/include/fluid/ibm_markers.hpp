#pragma once
// The surface markers the fluid receives every coupling window (DESIGN.md §3): per marker the
// position on the nominal surface of the solid, its velocity, unit outward normal, the surface
// area it stands for, the id of its solid particle, and the body it belongs to. The count may
// change from one window to the next (cracks make new surface). Structure of arrays, SI units,
// positions in the fluid's frame. Every fluid rank is given the same, complete set.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fsi::fluid {

using Vec3 = std::array<double, 3>;

struct MarkerSet {
  std::vector<Vec3> position;      // m, on the nominal surface (the IBM retracts it inwards)
  std::vector<Vec3> velocity;      // m/s
  std::vector<Vec3> normal;        // unit outward normal
  std::vector<Vec3> acceleration;  // m/s², dV/dt for the probe's ∂p/∂n at the wall; empty = 0
  std::vector<double> area;        // m²
  std::vector<std::int64_t> id;    // solid particle id (stable across windows)
  std::vector<int> body;           // body index ≥ 0 per marker; empty = every marker in body 0

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);  // every per-marker array (acceleration and body too)
  int body_of(std::size_t h) const { return body.empty() ? 0 : body[h]; }
  int body_count() const;      // 1 + the largest body index (1 when body is empty)
  // Throws fsi::UserError naming the first inconsistency (array lengths, |n| not 1, area ≤ 0,
  // non-finite values, negative body).
  void validate() const;
};

// Markers on a sphere of radius a (m) about centre: N = round(4πa²/spacing²) points on a
// Fibonacci spiral (roughly uniform spacing), each with area 4πa²/N, so the areas sum to
// 4πa² exactly. Velocity = the given translation, normals radial, ids first_id + h.
MarkerSet sphere_markers(const Vec3& centre, double radius, double spacing, const Vec3& velocity = {},
                         int body = 0, std::int64_t first_id = 0);
// Appends b's markers to a.
void append_markers(MarkerSet& a, const MarkerSet& b);

}  // namespace fsi::fluid
