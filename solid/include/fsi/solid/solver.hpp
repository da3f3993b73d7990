#pragma once
// The solid as a coupling participant sees it: one object holding the model, the integrator
// and the surface markers, with the calls a coupler makes per window —
//   markers()                 the fluid-facing particles (recomputed when bonds broke),
//   set_marker_tractions(t)   fluid tractions (Pa) at those markers -> force densities
//                             F = t A / V on the marker particles (DESIGN.md §4),
//   advance(t1)               sub-cycle to the window end,
//   save_state()/restore_state()  in-memory state for implicit schemes that repeat a window
//                             (restoring gives bit-identical re-runs),
//   set_breaking(on)          schedule phases (elastic without / with bond breaking).
#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

#include "fsi/solid/integrator.hpp"
#include "fsi/solid/markers.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

class SolidSolver {
 public:
  SolidSolver(SolidParams params, MPI_Comm comm);

  const SurfaceMarkers& markers();
  // Tractions in the order of the last markers() call; one entry per marker on this rank.
  void set_marker_tractions(std::span<const double> tx, std::span<const double> ty, std::span<const double> tz);
  long advance(double t1) { return verlet_.advance(t1); }
  double time() const { return model_.time; }
  double dt() const { return model_.dt; }
  void set_breaking(bool on) { model_.params.breaking = on; }

  struct State {
    std::vector<double> x, y, z, vx, vy, vz;
    std::vector<float> w;
    double time = 0.0, fracture_energy = 0.0;
    std::int64_t step = 0, broken = 0;
  };
  void save_state(State& s) const;
  void restore_state(const State& s);

  SolidModel& model() { return model_; }
  VelocityVerlet& integrator() { return verlet_; }

 private:
  SolidModel model_;
  VelocityVerlet verlet_;
  SurfaceMarkers markers_;
  std::vector<double> fx_, fy_, fz_;  // marker force densities scattered to owned particles
};

}  // namespace fsi::solid
