#pragma once
// The solid's time integrators behind one interface (the scene picks one by solid.dynamics):
// VelocityVerlet (below) sub-cycles the elastic waves; QuasiStatic (quasi_static.hpp) solves
// for equilibrium once per window. Both advance the model to t1 with the external force
// densities last set, and both can recompute the forces of a restored state.
//
// Velocity Verlet with mass-proportional viscous damping f_d = −ρ α v (α = solid.damping, 1/s),
// treated symmetrically (Verlet's half kicks with the damping at the start of the first and at
// the end of the second, solved for the new velocity):
//   v^{n+1/2} = v^n (1 − α h/2) + (h/2) a^n,  x^{n+1} = x^n + h v^{n+1/2},
//   v^{n+1}   = (v^{n+1/2} + (h/2) a^{n+1}) / (1 + α h/2),   a = (f_bond + f_contact + f_ext)/ρ.
// Clamped particles keep v = 0, prescribed ones move with their region's velocity.
// advance(t1) takes ceil((t1 − t)/dt) equal substeps, so every window ends exactly at t1 — the
// call the coupler makes once per coupling window. The blow-up guard checks every step
// locally and agrees across ranks every kGuardInterval steps and at the end of each window:
// a non-finite velocity or position or |v| h > blowup_velocity · Δ_s on any rank throws
// BlowUpError (on every rank, at the same step).
#include <span>

#include "fsi/timer.hpp"

namespace fsi::solid {

class SolidModel;

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Forces of the current state (after a restore or a restart read; bit-identical re-runs).
  virtual void compute_forces() = 0;
  // Advance from model.time to t1; returns the work done (Verlet: substeps; quasi-static:
  // equilibrium solves, 0 when skipped).
  virtual long advance(double t1) = 0;
  // External force densities (N/m^3) per owned particle added to the load regions' body
  // force, held until changed (e.g. each window).
  void set_external_force(std::span<const double> fx, std::span<const double> fy, std::span<const double> fz);

 protected:
  explicit Integrator(SolidModel& model);
  SolidModel& m_;
};

class VelocityVerlet final : public Integrator {
 public:
  // Computes the forces of the current state (needed by the first half kick).
  explicit VelocityVerlet(SolidModel& model);
  void compute_forces() override;
  void step(double h);
  // Advance from model.time to t1; returns the number of substeps. At the end of a window in
  // which bonds broke the stable step is refreshed (SolidModel::refresh_stable_dt).
  long advance(double t1) override;

  // Wall time per stage (s): kicks + drift, ghost exchange, bond forces, contact, guard.
  struct Timers {
    Stopwatch integrate, exchange, bonds, contact, guard;
  };
  const Timers& timers() const { return timers_; }

 static constexpr long kGuardInterval = 10;

 private:
  void local_guard();
  void check_blowup(double h);
  double guard_vmax2_ = 0.0;
  bool guard_finite_ = true;
  Timers timers_;
};

}  // namespace fsi::solid
