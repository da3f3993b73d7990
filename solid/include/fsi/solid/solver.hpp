#pragma once
// The solid as a coupling participant sees it: one object holding the model, the integrator
// and the surface markers, with the calls a coupler makes per window —
//   markers()                 the fluid-facing particles (recomputed when bonds broke),
//   set_marker_tractions(t)   fluid tractions (Pa) at those markers -> force densities
//                             F = t A / V on the marker particles (DESIGN.md §4),
//   advance(t1)               to the window end by the scene's integrator: sub-cycled
//                             velocity Verlet, or one quasi-static equilibrium (quasi_static.hpp),
//   save_state()/restore_state()  in-memory state for implicit schemes that repeat a window
//                             (restoring gives bit-identical re-runs),
//   set_breaking(on)          schedule phases (elastic without / with bond breaking),
//   set_quasi_static(on)      schedule phases: switch between the two integrators (a solver
//                             built with both, e.g. quasi-static elastic, dynamic fracture).
#include <mpi.h>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "fsi/solid/integrator.hpp"
#include "fsi/solid/markers.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

class QuasiStatic;

// The integrator the scene asks for (solid.dynamics).
std::unique_ptr<Integrator> make_integrator(SolidModel& model);

class SolidSolver {
 public:
  // both_integrators: build the velocity Verlet and the quasi-static integrator at the start
  // (set_quasi_static then switches between them; the quasi-static one removes the medium's
  // mechanisms and loose clusters at construction, so they are gone in every phase).
  SolidSolver(SolidParams params, MPI_Comm comm, bool both_integrators = false);
  ~SolidSolver();

  // Recomputed (update_markers) only when the state moved since the last call.
  const SurfaceMarkers& markers();
  // The next markers() recomputes them (a caller edited positions or velocities directly).
  void invalidate_markers() { markers_valid_ = false; }
  long marker_updates() const { return marker_updates_; }  // recomputations since construction
  // Tractions in the order of the last markers() call; one entry per marker on this rank.
  void set_marker_tractions(std::span<const double> tx, std::span<const double> ty, std::span<const double> tz);
  long advance(double t1) { return integrator_->advance(t1); }
  // The same with the step capped at max_dt (> 0; 0 = no cap) for this call only (a coupler's
  // Advance.max_dt). The solid's own step is kept — including a larger one that breaking made
  // possible during the call (SolidModel::refresh_stable_dt) — so callers need not cache it.
  long advance(double t1, double max_dt);
  double time() const { return model_.time; }
  double dt() const { return model_.dt; }
  void set_breaking(bool on) { model_.params.breaking = on; }
  // Switches the active integrator (a solver built with both_integrators; else a UserError when
  // it differs from the scene's). Verlet starts from the current state's velocities and forces
  // (computed without breaking: bonds break in the window's steps);
  // the quasi-static one solves in its next window whatever the load (no skip on a stale load).
  void set_quasi_static(bool on);
  // The quasi-static integrator when this solver has one (active or not), else null.
  const QuasiStatic* quasi_static() const { return quasi_static_.get(); }
  bool is_quasi_static() const { return model_.params.quasi_static; }

  struct State {
    std::vector<double> x, y, z, vx, vy, vz;
    std::vector<float> w;
    std::vector<Motion> motion;  // eroded particles (quasi-static)
    std::vector<std::uint8_t> marker_allowed;
    std::vector<double> solved_ex, solved_ey, solved_ez;  // quasi-static: last solved load
    double time = 0.0, fracture_energy = 0.0, dt = 0.0, dt_limit = 0.0;
    std::int64_t step = 0, broken = 0;
    std::int32_t dt_break_level = 0;
    bool solved = false, solved_broke_checked = false;
  };
  void save_state(State& s) const;
  void restore_state(const State& s);

  SolidModel& model() { return model_; }
  Integrator& integrator() { return *integrator_; }

 private:
  SolidModel model_;
  std::unique_ptr<VelocityVerlet> verlet_;     // either may be null (not needed by the scene)
  std::unique_ptr<QuasiStatic> quasi_static_;
  Integrator* integrator_ = nullptr;  // the active one (model_.params.quasi_static)
  SurfaceMarkers markers_;
  bool markers_valid_ = false;
  std::int64_t markers_step_ = 0;  // model_.step of the last recomputation
  long marker_updates_ = 0;
  std::vector<double> fx_, fy_, fz_;  // marker force densities scattered to owned particles
};

}  // namespace fsi::solid
