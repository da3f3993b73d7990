// Rigid bodies: surface points checked against closed-surface identities (Σ A = surface area,
// Σ n A = 0, Σ (x·n) A = 3V by the divergence theorem) for each shape and for combined
// geometries with analytic volumes; prescribed motion against its own derivatives; the body load.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fsi/error.hpp"
#include "fsi/rigid/body_load.hpp"
#include "fsi/rigid/motion.hpp"
#include "fsi/rigid/surface_points.hpp"

namespace {
using fsi::rigid::SurfacePoints;
using fsi::rigid::Vec3;
using fsi::solid::Geometry;
using fsi::solid::Shape;
constexpr double pi = std::numbers::pi;

Shape sphere(Vec3 c, double r) {
  Shape s;
  s.kind = Shape::Kind::Sphere;
  s.center = c;
  s.radius = r;
  return s;
}
Shape box(Vec3 lo, Vec3 hi) {
  Shape s;
  s.kind = Shape::Kind::Box;
  s.min = lo;
  s.max = hi;
  return s;
}
Shape cylinder(Vec3 p0, Vec3 p1, double r) {
  Shape s;
  s.kind = Shape::Kind::Cylinder;
  s.p0 = p0;
  s.p1 = p1;
  s.radius = r;
  return s;
}

struct Moments {
  double area = 0.0, volume = 0.0;  // Σ A, Σ (x·n) A / 3
  Vec3 normal_sum{};                // Σ n A
};
Moments moments(const SurfacePoints& s) {
  Moments m;
  for (std::size_t k = 0; k < s.size(); ++k) {
    m.area += s.area[k];
    double xn = 0.0;
    for (int d = 0; d < 3; ++d) {
      m.normal_sum[d] += s.normal[k][d] * s.area[k];
      xn += s.position[k][d] * s.normal[k][d];
    }
    m.volume += xn * s.area[k] / 3.0;
  }
  return m;
}
void expect_closed(const Moments& m, double scale) {
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(m.normal_sum[d], 0.0, 1e-2 * scale) << "component " << d;
}

TEST(RigidSurface, SphereAreaExactPointsOnSurfaceVolumeByDivergence) {
  const double r = 0.5, h = 0.05;
  const auto s = fsi::rigid::sample_shape(sphere({1.0, 2.0, 3.0}, r), h);
  const auto m = moments(s);
  EXPECT_NEAR(m.area, 4.0 * pi * r * r, 1e-12);
  for (std::size_t k = 0; k < s.size(); ++k)
    EXPECT_NEAR(std::hypot(s.position[k][0] - 1.0, s.position[k][1] - 2.0, s.position[k][2] - 3.0), r, 1e-12);
  // Σ(x·n)A = Σ(c·n)A + r ΣA: the first term is the lattice's imbalance, small for a Fibonacci set.
  EXPECT_NEAR(m.volume, 4.0 / 3.0 * pi * r * r * r, 1e-3 * r * r * r);
  expect_closed(m, r * r);
  EXPECT_LE(s.area[0], 1.0001 * h * h);  // each point stands for at most a spacing² patch
}

TEST(RigidSurface, BoxAndCylinderExact) {
  const auto b = moments(fsi::rigid::sample_shape(box({0.0, 0.0, 0.0}, {1.0, 0.5, 0.25}), 0.07));
  EXPECT_NEAR(b.area, 2.0 * (0.5 + 0.25 + 0.125), 1e-12);
  EXPECT_NEAR(b.volume, 0.125, 1e-12);
  expect_closed(b, 1e-10);
  const double r = 0.2, len = 1.0;
  const auto c = moments(fsi::rigid::sample_shape(cylinder({0.1, 0.2, 0.3}, {0.7, 1.0, 0.3}, r), 0.03));
  EXPECT_NEAR(c.area, 2.0 * pi * r * len + 2.0 * pi * r * r, 1e-10);
  EXPECT_NEAR(c.volume, pi * r * r * len, 1e-3 * pi * r * r * len);
  expect_closed(c, 1e-4);
}

TEST(RigidSurface, UnionOfOverlappingSpheresMatchesLensVolume) {
  const double r = 0.3, d = 0.3;  // centres d apart: V = 2·(4/3)πr³ − lens, lens = π(4r+d)(2r−d)²/12
  Geometry g;
  g.ops.push_back({sphere({0.0, 0.0, 0.0}, r), false});
  g.ops.push_back({sphere({d, 0.0, 0.0}, r), false});
  const auto m = moments(fsi::rigid::sample_geometry(g, 0.01));
  const double lens = pi * (4.0 * r + d) * (2.0 * r - d) * (2.0 * r - d) / 12.0;
  const double volume = 2.0 * 4.0 / 3.0 * pi * r * r * r - lens;
  // Area of the union: two spheres minus the two caps of height r − d/2 inside the other.
  const double area = 2.0 * (4.0 * pi * r * r - 2.0 * pi * r * (r - d / 2.0));
  EXPECT_NEAR(m.volume, volume, 1e-2 * volume);
  EXPECT_NEAR(m.area, area, 1e-2 * area);
  expect_closed(m, r * r);
}

TEST(RigidSurface, BoxWithSphericalCavityFacesInward) {
  Geometry g;
  g.ops.push_back({box({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}), false});
  g.ops.push_back({sphere({0.5, 0.5, 0.5}, 0.25), true});
  const auto s = fsi::rigid::sample_geometry(g, 0.02);
  const auto m = moments(s);
  const double volume = 1.0 - 4.0 / 3.0 * pi * 0.25 * 0.25 * 0.25;
  EXPECT_NEAR(m.volume, volume, 1e-3);
  EXPECT_NEAR(m.area, 6.0 + 4.0 * pi * 0.0625, 1e-10);
}

TEST(RigidSurface, TouchingBoxesDropTheSharedFace) {
  Geometry g;
  g.ops.push_back({box({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}), false});
  g.ops.push_back({box({1.0, 0.0, 0.0}, {2.0, 1.0, 1.0}), false});
  const auto m = moments(fsi::rigid::sample_geometry(g, 0.1));
  EXPECT_NEAR(m.area, 10.0, 1e-10);  // a 2×1×1 box
  EXPECT_NEAR(m.volume, 2.0, 1e-10);
}

TEST(RigidMotion, VelocityAndAccelerationAreDerivatives) {
  fsi::rigid::Motion m;
  m.kind = fsi::rigid::Motion::Kind::Oscillating;
  m.amplitude = {0.1, -0.02, 0.0};
  m.frequency = 3.0;
  m.phase = 0.4;
  const double t = 0.123, e = 1e-6;
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(m.velocity_at(t)[d], (m.displacement(t + e)[d] - m.displacement(t - e)[d]) / (2 * e), 1e-6);
    EXPECT_NEAR(m.acceleration(t)[d], (m.velocity_at(t + e)[d] - m.velocity_at(t - e)[d]) / (2 * e), 1e-4);
  }
  m.kind = fsi::rigid::Motion::Kind::Translating;
  m.velocity = {1.0, 2.0, 3.0};
  EXPECT_DOUBLE_EQ(m.displacement(2.0)[2], 6.0);
  EXPECT_THROW(fsi::rigid::motion_kind("spinning"), std::exception);
}

TEST(RigidLoad, UniformPressureGivesNoForceAndShearGivesForceAndTorque) {
  const auto s = fsi::rigid::sample_shape(box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}), 0.1);
  std::vector<double> pressure(3 * s.size()), shear(3 * s.size(), 0.0);
  for (std::size_t k = 0; k < s.size(); ++k)
    for (int d = 0; d < 3; ++d) pressure[3 * k + d] = -2.0 * s.normal[k][d];  // t = −p n, p = 2 Pa
  const auto lp = fsi::rigid::integrate_load(s.position, s.area, pressure, {0.0, 0.0, 0.0});
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(lp.force[d], 0.0, 1e-12);
  // Traction +x on the top face (y = +0.5) only: F = (1, 0, 0) N, torque about 0 = r × F = −0.5 ez.
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.normal[k][1] > 0.5) shear[3 * k] = 1.0;
  const auto ls = fsi::rigid::integrate_load(s.position, s.area, shear, {0.0, 0.0, 0.0});
  EXPECT_NEAR(ls.force[0], 1.0, 1e-12);
  EXPECT_NEAR(ls.torque[2], -0.5, 1e-12);
}

}  // namespace

#include "fsi/config.hpp"
#include "fsi/rigid/rigid_body.hpp"
#include "fsi/rigid/schema.hpp"

namespace {

fsi::rigid::RigidBody body_from(const std::string& extra) {
  auto scene = fsi::config::Scene::parse(
      "[solid]\nspacing = 0.05\ndensity = 1000.0\n" + extra +
          "[[solid.shape]]\nkind = \"sphere\"\ncenter = [0.5, 0.5, 0.5]\nradius = 0.2\n",
      "rigid.toml", {});
  scene.validate(fsi::rigid::rigid_schema(), {"*"});
  return fsi::rigid::RigidBody(scene.table("solid"));
}

TEST(RigidBody, SolidSceneReadsAsFixedSphereWithMarkersAndExactCheckpoint) {
  auto b = body_from("");
  EXPECT_EQ(b.motion().kind, fsi::rigid::Motion::Kind::Fixed);
  EXPECT_NEAR(b.reference_point()[0], 0.5, 1e-15);
  const std::size_t n = b.marker_count();
  ASSERT_GT(n, 50u);
  std::vector<double> x(3 * n), a(n), t(3 * n, 0.0);
  b.positions(x);
  b.areas(a);
  double area = 0.0;
  for (double v : a) area += v;
  EXPECT_NEAR(area, 4.0 * pi * 0.04, 1e-12);
  for (std::size_t k = 0; k < n; ++k) t[3 * k] = 3.0;  // uniform 3 Pa along x
  b.set_time(0.25);
  EXPECT_NEAR(b.apply_tractions(t).force[0], 3.0 * area, 1e-12);
  auto c = body_from("");
  c.deserialize(b.serialize(), "test");
  EXPECT_EQ(c.time(), b.time());
  EXPECT_EQ(c.load().force[0], b.load().force[0]);
  EXPECT_THROW(c.deserialize("rigid-body 1\nnan\n0 0 0\n0 0 0\n", "bad"), fsi::UserError);
}

TEST(RigidBody, OscillatingMarkersMoveWithTheBody) {
  auto b = body_from("motion = \"oscillating\"\nmotion_amplitude = [0.01, 0.0, 0.0]\nmotion_frequency = 2.0\n");
  const std::size_t n = b.marker_count();
  std::vector<double> x0(3 * n), x1(3 * n), v(3 * n);
  b.positions(x0);
  b.set_time(0.125);  // a quarter period: displacement = amplitude, velocity 0
  b.positions(x1);
  b.velocities(v);
  EXPECT_NEAR(x1[0] - x0[0], 0.01, 1e-15);
  EXPECT_NEAR(v[0], 0.0, 1e-12);
  EXPECT_THROW(body_from("motion = \"oscillating\"\n"), fsi::UserError);  // no frequency
}

}  // namespace
