#pragma once
// Solid geometry from the scene: boxes, spheres and cylinders combined by union ("add") and
// difference ("subtract") in file order, and named regions (clamp, prescribed velocity, load,
// no-fail, no-marker) that select particles by a shape.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "fsi/config.hpp"
#include "fsi/solid/porous_medium.hpp"

namespace fsi::solid {

using Vec3 = std::array<double, 3>;

struct Shape {
  enum class Kind { Box, Sphere, Cylinder, Porous };
  Kind kind = Kind::Box;
  Vec3 min{}, max{};     // box corners (m)
  Vec3 center{};         // sphere centre (m)
  double radius = 0.0;   // sphere / cylinder radius (m)
  Vec3 p0{}, p1{};       // cylinder axis end points (m)
  std::shared_ptr<const PorousMedium> porous;  // porous medium in the box min..max
  bool contains(const Vec3& x) const;
  void bounds(Vec3& lo, Vec3& hi) const;  // axis-aligned bounding box
};

// Union/difference of shapes applied in order: a point is solid if the last shape containing
// it was added (not subtracted).
struct Geometry {
  struct Op {
    Shape shape;
    bool subtract = false;
  };
  std::vector<Op> ops;
  bool contains(const Vec3& x) const;
  void bounds(Vec3& lo, Vec3& hi) const;  // bounds of the added shapes
};

struct Region {
  enum class Kind { Clamp, Velocity, Load, NoFail, NoMarker };
  std::string name;
  Kind kind = Kind::Clamp;
  Shape shape;
  Vec3 velocity{};       // m/s, Kind::Velocity
  Vec3 force_density{};  // N/m^3, Kind::Load
};

// Reads [[solid.shape]] and [[solid.region]] (validated with solid_schema()). `spacing` is the
// lattice spacing a porous medium's porosity is measured on (0: porous shapes are refused).
Shape shape_from_table(const config::Table& t, double spacing = 0.0);
Geometry geometry_from_tables(const std::vector<config::Table>& shapes, double spacing);
std::vector<Region> regions_from_tables(const std::vector<config::Table>& regions);

}  // namespace fsi::solid
