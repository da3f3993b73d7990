#pragma once
// A rigid body with prescribed motion as a coupling participant's state: its surface markers at
// the current time and the load the fluid last applied. The motion is analytic, so the state is
// the time alone; save/restore and checkpoints are exact.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fsi/config.hpp"
#include "fsi/rigid/body_load.hpp"
#include "fsi/rigid/motion.hpp"
#include "fsi/rigid/surface_points.hpp"

namespace fsi::rigid {

class RigidBody {
 public:
  // Reads the scene's "solid" section (rigid_schema()).
  explicit RigidBody(const config::Table& solid);

  std::size_t marker_count() const { return reference_.size(); }
  double time() const { return time_; }
  void set_time(double t) { time_ = t; }

  // Markers at the current time: ids (stable: the surface point index), positions, velocities,
  // outward normals (the body translates only), areas; 3 values per point interleaved.
  std::span<const std::int64_t> ids() const { return ids_; }
  void positions(std::span<double> out) const;
  void velocities(std::span<double> out) const;
  void normals(std::span<double> out) const;
  void areas(std::span<double> out) const;

  // Integrates tractions (Pa, 3 per marker, marker order) at the current positions.
  const BodyLoad& apply_tractions(std::span<const double> traction);
  const BodyLoad& load() const { return load_; }
  const Motion& motion() const { return motion_; }
  const Vec3& reference_point() const { return reference_point_; }

  // Exact state as text (time and load, 17 digits) for checkpoints.
  std::string serialize() const;
  void deserialize(const std::string& text, const std::string& source);

 private:
  SurfacePoints reference_;  // at t = 0
  std::vector<std::int64_t> ids_;
  std::vector<Vec3> current_;  // positions scratch for the load (no allocation per window)
  Motion motion_;
  Vec3 reference_point_{};
  double time_ = 0.0;
  BodyLoad load_;
};

}  // namespace fsi::rigid
