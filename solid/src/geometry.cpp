#include "fsi/solid/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fsi/error.hpp"

namespace fsi::solid {

namespace {
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 vec3(const config::Table& t, const std::string& key) {
  const auto v = t.reals(key);
  if (v.size() != 3) t.fail(key, "expected 3 numbers [x, y, z]");
  return {v[0], v[1], v[2]};
}
}  // namespace

bool Shape::contains(const Vec3& x) const {
  switch (kind) {
    case Kind::Box:
      return x[0] >= min[0] && x[0] <= max[0] && x[1] >= min[1] && x[1] <= max[1] && x[2] >= min[2] &&
             x[2] <= max[2];
    case Kind::Sphere: {
      const Vec3 d = sub(x, center);
      return dot(d, d) <= radius * radius;
    }
    case Kind::Cylinder: {
      const Vec3 axis = sub(p1, p0);
      const double len2 = dot(axis, axis);
      const Vec3 d = sub(x, p0);
      const double t = dot(d, axis) / len2;
      if (t < 0.0 || t > 1.0) return false;
      const double r2 = dot(d, d) - t * t * len2;
      return r2 <= radius * radius;
    }
    case Kind::Porous:
      return porous->contains(x);
  }
  return false;
}

void Shape::bounds(Vec3& lo, Vec3& hi) const {
  switch (kind) {
    case Kind::Box:
    case Kind::Porous:
      lo = min;
      hi = max;
      return;
    case Kind::Sphere:
      for (int d = 0; d < 3; ++d) {
        lo[d] = center[d] - radius;
        hi[d] = center[d] + radius;
      }
      return;
    case Kind::Cylinder: {
      // Exact box of the end disks: extent r √(1 − n_d²) along d (n = unit axis).
      const Vec3 a = sub(p1, p0);
      const double len = std::sqrt(dot(a, a));
      for (int d = 0; d < 3; ++d) {
        const double nd = a[d] / len;
        const double e = radius * std::sqrt(std::max(0.0, 1.0 - nd * nd));
        lo[d] = std::min(p0[d], p1[d]) - e;
        hi[d] = std::max(p0[d], p1[d]) + e;
      }
      return;
    }
  }
}

bool Geometry::contains(const Vec3& x) const {
  bool inside = false;
  for (const auto& op : ops)
    if (op.shape.contains(x)) inside = !op.subtract;
  return inside;
}

void Geometry::bounds(Vec3& lo, Vec3& hi) const {
  const double inf = std::numeric_limits<double>::infinity();
  lo = {inf, inf, inf};
  hi = {-inf, -inf, -inf};
  for (const auto& op : ops) {
    if (op.subtract) continue;
    Vec3 a, b;
    op.shape.bounds(a, b);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], a[d]);
      hi[d] = std::max(hi[d], b[d]);
    }
  }
}

Shape shape_from_table(const config::Table& t, double spacing) {
  Shape s;
  const std::string kind = t.string("kind");
  if (kind == "box") {
    s.kind = Shape::Kind::Box;
    s.min = vec3(t, "min");
    s.max = vec3(t, "max");
    for (int d = 0; d < 3; ++d)
      if (s.max[d] < s.min[d]) t.fail("max", "box max must be >= min in every direction");
  } else if (kind == "sphere") {
    s.kind = Shape::Kind::Sphere;
    s.center = vec3(t, "center");
    s.radius = t.real("radius");
    if (s.radius <= 0.0) t.fail("radius", "a sphere needs radius > 0");
  } else if (kind == "porous") {
    if (!(spacing > 0.0)) t.fail("kind", "a porous medium is a [[solid.shape]], not a region");
    s.kind = Shape::Kind::Porous;
    s.min = vec3(t, "min");
    s.max = vec3(t, "max");
    PorousSpec p;
    p.min = s.min;
    p.max = s.max;
    p.diameter = t.real("diameter");
    p.porosity = t.real("porosity");
    p.seed = std::uint64_t(t.integer("seed"));
    p.mode = t.string("mode") == "void-spheres" ? PorousSpec::Mode::VoidSpheres : PorousSpec::Mode::SolidSpheres;
    p.spacing = spacing;
    if (p.diameter <= 0.0) t.fail("diameter", "a porous medium needs a sphere diameter > 0");
    try {
      s.porous = std::make_shared<const PorousMedium>(p);
    } catch (const UserError& e) {
      t.fail("porosity", e.what());
    }
  } else {
    s.kind = Shape::Kind::Cylinder;
    s.p0 = vec3(t, "p0");
    s.p1 = vec3(t, "p1");
    s.radius = t.real("radius");
    const Vec3 a = sub(s.p1, s.p0);
    if (s.radius <= 0.0) t.fail("radius", "a cylinder needs radius > 0");
    if (dot(a, a) <= 0.0) t.fail("p1", "cylinder axis end points p0 and p1 must differ");
  }
  return s;
}

Geometry geometry_from_tables(const std::vector<config::Table>& shapes, double spacing) {
  Geometry g;
  for (const auto& t : shapes) g.ops.push_back({shape_from_table(t, spacing), t.string("op") == "subtract"});
  if (g.ops.empty() || std::all_of(g.ops.begin(), g.ops.end(), [](auto& o) { return o.subtract; }))
    throw UserError("solid: the scene needs at least one [[solid.shape]] with op = \"add\"");
  return g;
}

std::vector<Region> regions_from_tables(const std::vector<config::Table>& regions) {
  std::vector<Region> out;
  for (const auto& t : regions) {
    Region r;
    r.name = t.string("name");
    const std::string kind = t.string("type");
    r.kind = kind == "clamp"      ? Region::Kind::Clamp
             : kind == "velocity" ? Region::Kind::Velocity
             : kind == "load"     ? Region::Kind::Load
             : kind == "nofail"   ? Region::Kind::NoFail
                                  : Region::Kind::NoMarker;
    r.shape = shape_from_table(t);
    r.velocity = vec3(t, "velocity");
    r.force_density = vec3(t, "force_density");
    out.push_back(r);
  }
  return out;
}

}  // namespace fsi::solid
