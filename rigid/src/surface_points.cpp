#include "fsi/rigid/surface_points.hpp"

#include <cmath>
#include <numbers>
#include <numeric>

#include "fsi/error.hpp"

namespace fsi::rigid {

namespace {
using solid::Shape;

Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
int cells(double length, double spacing) { return std::max(1, int(std::ceil(length / spacing - 1e-9))); }

void push(SurfacePoints& s, const Vec3& x, const Vec3& n, double a) {
  s.position.push_back(x);
  s.normal.push_back(n);
  s.area.push_back(a);
}

// Fibonacci lattice: equal-area bands in z, golden-angle steps in azimuth (González 2010).
void sample_sphere(const Shape& sh, double spacing, SurfacePoints& s) {
  const double r = sh.radius;
  const int n = std::max(4, int(std::ceil(4.0 * std::numbers::pi * r * r / (spacing * spacing))));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const double a = 4.0 * std::numbers::pi * r * r / n;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double rho = std::sqrt(1.0 - z * z);
    const double phi = golden * i;
    const Vec3 nrm{rho * std::cos(phi), rho * std::sin(phi), z};
    push(s, add(sh.center, scale(nrm, r)), nrm, a);
  }
}

void sample_box(const Shape& sh, double spacing, SurfacePoints& s) {
  for (int d = 0; d < 3; ++d) {
    const int u = (d + 1) % 3, v = (d + 2) % 3;
    const double lu = sh.max[u] - sh.min[u], lv = sh.max[v] - sh.min[v];
    const int nu = cells(lu, spacing), nv = cells(lv, spacing);
    const double a = (lu / nu) * (lv / nv);
    for (int side = 0; side < 2; ++side) {
      Vec3 n{0.0, 0.0, 0.0};
      n[d] = side ? 1.0 : -1.0;
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
          Vec3 x{};
          x[d] = side ? sh.max[d] : sh.min[d];
          x[u] = sh.min[u] + (i + 0.5) * lu / nu;
          x[v] = sh.min[v] + (j + 0.5) * lv / nv;
          push(s, x, n, a);
        }
    }
  }
}

// Side: segments × rings of equal area; ends: a central disk of area ≈ dr², then rings of width
// dr ≤ spacing, each split into segments about dr long.
void sample_cylinder(const Shape& sh, double spacing, SurfacePoints& s) {
  const Vec3 axis{sh.p1[0] - sh.p0[0], sh.p1[1] - sh.p0[1], sh.p1[2] - sh.p0[2]};
  const double len = norm(axis);
  const Vec3 e = scale(axis, 1.0 / len);
  const Vec3 helper = std::abs(e[0]) < 0.9 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
  const Vec3 e1 = scale(cross(e, helper), 1.0 / norm(cross(e, helper)));
  const Vec3 e2 = cross(e, e1);
  const double r = sh.radius, pi = std::numbers::pi;
  const auto radial = [&](double theta) { return add(scale(e1, std::cos(theta)), scale(e2, std::sin(theta))); };
  const int nt = cells(2.0 * pi * r, spacing), nl = cells(len, spacing);
  for (int j = 0; j < nl; ++j)
    for (int i = 0; i < nt; ++i) {
      const Vec3 n = radial(2.0 * pi * (i + 0.5) / nt);
      push(s, add(add(sh.p0, scale(e, len * (j + 0.5) / nl)), scale(n, r)), n, 2.0 * pi * r * len / (nt * nl));
    }
  const int nr = cells(r, spacing);
  const double r_core = std::min(r, (r / nr) / std::sqrt(pi));  // central disk area = dr²
  const int rings = r_core < r ? cells(r - r_core, spacing) : 0;
  const double dr = rings ? (r - r_core) / rings : 0.0;
  for (int end = 0; end < 2; ++end) {
    const Vec3 centre = end ? sh.p1 : sh.p0;
    const Vec3 n = scale(e, end ? 1.0 : -1.0);
    push(s, centre, n, pi * r_core * r_core);
    for (int k = 0; k < rings; ++k) {
      const double ra = r_core + k * dr, rb = ra + dr, rm = 0.5 * (ra + rb);
      const int ns = std::max(3, int(std::lround(2.0 * pi * rm / dr)));
      for (int i = 0; i < ns; ++i)
        push(s, add(centre, scale(radial(2.0 * pi * (i + 0.5) / ns), rm)), n, pi * (rb * rb - ra * ra) / ns);
    }
  }
}
}  // namespace

double SurfacePoints::total_area() const { return std::accumulate(area.begin(), area.end(), 0.0); }

SurfacePoints sample_shape(const Shape& shape, double spacing) {
  if (!(spacing > 0.0)) throw UserError("surface point spacing must be > 0 (got " + std::to_string(spacing) + ")");
  SurfacePoints s;
  switch (shape.kind) {
    case Shape::Kind::Sphere: sample_sphere(shape, spacing, s); break;
    case Shape::Kind::Box: sample_box(shape, spacing, s); break;
    case Shape::Kind::Cylinder: sample_cylinder(shape, spacing, s); break;
    case Shape::Kind::Porous: throw UserError("fsi-rigid has no surface for a porous shape; use fsi-solid");
  }
  return s;
}

SurfacePoints sample_geometry(const solid::Geometry& geometry, double spacing) {
  SurfacePoints out;
  const double probe = 1e-2 * spacing;
  for (const auto& op : geometry.ops) {
    const SurfacePoints s = sample_shape(op.shape, spacing);
    const double sign = op.subtract ? -1.0 : 1.0;  // outward of the result
    for (std::size_t k = 0; k < s.size(); ++k) {
      const Vec3 n = scale(s.normal[k], sign);
      const bool solid_behind = geometry.contains(add(s.position[k], scale(n, -probe)));
      const bool void_ahead = !geometry.contains(add(s.position[k], scale(n, probe)));
      if (solid_behind && void_ahead) push(out, s.position[k], n, s.area[k]);
    }
  }
  if (out.size() == 0) throw UserError("the rigid body's geometry has no surface (no [[solid.shape]] added?)");
  return out;
}

}  // namespace fsi::rigid
