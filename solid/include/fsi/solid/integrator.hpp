#pragma once
// Velocity Verlet with mass-proportional viscous damping f_d = −ρ α v (α = solid.damping, 1/s),
// treated symmetrically (Verlet's half kicks with the damping at the start of the first and at
// the end of the second, solved for the new velocity):
//   v^{n+1/2} = v^n (1 − α h/2) + (h/2) a^n,  x^{n+1} = x^n + h v^{n+1/2},
//   v^{n+1}   = (v^{n+1/2} + (h/2) a^{n+1}) / (1 + α h/2),   a = (f_bond + f_contact + f_ext)/ρ.
// Clamped particles keep v = 0, prescribed ones move with their region's velocity.
// advance(t1) takes ceil((t1 − t)/dt) equal substeps, so every window ends exactly at t1 — the
// call the coupler makes once per coupling window. Each step ends with the blow-up guard:
// a non-finite velocity or |v| h > blowup_velocity · Δ_s on any rank throws BlowUpError.
#include <span>

namespace fsi::solid {

class SolidModel;

class VelocityVerlet {
 public:
  // Computes the forces of the current state (needed by the first half kick).
  explicit VelocityVerlet(SolidModel& model);
  void compute_forces();
  void step(double h);
  // Advance from model.time to t1; returns the number of substeps.
  long advance(double t1);
  // External force densities (N/m^3) per owned particle, held until changed (e.g. each window).
  void set_external_force(std::span<const double> fx, std::span<const double> fy,
                          std::span<const double> fz);

 private:
  void check_blowup(double h) const;
  SolidModel& m_;
};

}  // namespace fsi::solid
