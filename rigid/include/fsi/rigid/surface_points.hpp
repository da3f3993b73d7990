#pragma once
// Surface points of a solid geometry (the solid's shape vocabulary: boxes, spheres, cylinders
// combined by union and difference): positions on the nominal surface, outward unit normals and
// the area each point stands for. These are a rigid body's immersed-boundary markers.
#include <cstddef>
#include <vector>

#include "fsi/solid/geometry.hpp"

namespace fsi::rigid {

using solid::Vec3;

struct SurfacePoints {
  std::vector<Vec3> position;  // m
  std::vector<Vec3> normal;    // outward unit normal
  std::vector<double> area;    // m^2
  std::size_t size() const { return area.size(); }
  double total_area() const;
};

// Points on one shape's surface, each standing for a patch of side ≈ `spacing` (m) or less:
// sphere: a Fibonacci lattice of N = ceil(4πr²/spacing²) equal-area points; box: cell centres
// of each face split into cells ≤ spacing; cylinder: a ring-by-segment grid on the side and
// concentric rings on the end disks. Areas sum to the shape's surface area exactly.
SurfacePoints sample_shape(const solid::Shape& shape, double spacing);

// Points on the surface of a combined geometry: every op's shape is sampled and a point is kept
// where the geometry changes from solid to void across it (tested at ±`probe` along the shape's
// normal, default spacing/100), with the normal turned outward of the result (a subtracted
// shape's points face into it). Faces shared by touching shapes are dropped.
SurfacePoints sample_geometry(const solid::Geometry& geometry, double spacing);

}  // namespace fsi::rigid
