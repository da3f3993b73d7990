#pragma once
// In-memory copy of the solid's evolving state for implicit coupling iterations: positions
// (owned + ghosts), velocities, bond weights, damage, time, step and fracture counters. Restoring
// it and recomputing the forces reproduces the state at the window start exactly (as the
// checkpoint restart does: same positions and weights give the same force sums). The contact list
// is not saved: it is rebuilt from the restored positions when its skin criterion asks.
#include <cstdint>
#include <vector>

namespace fsi::solid {

class SolidModel;

class SolidSnapshot {
 public:
  // Copies into buffers sized on the first call (no allocation afterwards for a fixed model).
  void save(const SolidModel& m);
  // Back into the model; marks the markers for recomputation. Call compute_forces() afterwards.
  void restore(SolidModel& m) const;
  bool empty() const { return !valid_; }

 private:
  std::vector<double> x_, y_, z_, vx_, vy_, vz_, damage_;
  std::vector<float> w_;
  double time_ = 0.0, fracture_energy_ = 0.0;
  std::int64_t step_ = 0, broken_ = 0;
  bool valid_ = false;
};

}  // namespace fsi::solid
