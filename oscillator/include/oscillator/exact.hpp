#pragma once
// Exact solution of the two-mass oscillator wall-k1-m1-k12-m2-k2-wall by modal decomposition:
// M x'' + K x = 0, M = diag(m1, m2), K = [[k1 + k12, -k12], [-k12, k2 + k12]].
// Generalised eigenproblem K phi = omega^2 M phi with M-orthonormal modes; modal coordinates
// q_i(t) = q0_i cos(omega_i t) + (qd0_i / omega_i) sin(omega_i t), q0 = Phi^T M x0.
// Also the monolithic trapezoid (Newmark average acceleration) solution, the reference the
// implicit partitioned schemes converge to.
#include <array>

namespace fsi::oscillator {

struct OscillatorParams {
  double m1 = 1.0;   // kg
  double m2 = 1.0;   // kg
  double k1 = 1.0;   // N/m, wall - mass 1
  double k12 = 1.0;  // N/m, mass 1 - mass 2
  double k2 = 1.0;   // N/m, mass 2 - wall
  std::array<double, 2> x0{1.0, 0.0};  // m, initial positions (mass 1, mass 2)
  std::array<double, 2> v0{0.0, 0.0};  // m/s, initial velocities
};

struct OscillatorState {
  std::array<double, 2> x{};  // m
  std::array<double, 2> v{};  // m/s
};

class OscillatorExact {
 public:
  explicit OscillatorExact(const OscillatorParams& p);  // throws UserError for m, k <= 0
  OscillatorState at(double t) const;
  std::array<double, 2> omega() const { return omega_; }  // rad/s, ascending
  double energy(const OscillatorState& s) const;          // J, kinetic + potential

 private:
  OscillatorParams p_;
  std::array<double, 2> omega_{};
  std::array<std::array<double, 2>, 2> phi_{};  // phi_[dof][mode], M-orthonormal
  std::array<double, 2> q0_{};
  std::array<double, 2> qd0_{};
};

// Monolithic trapezoid rule with n equal steps from 0 to t_end (2nd order, energy-conserving).
OscillatorState oscillator_trapezoid(const OscillatorParams& p, double t_end, int steps);

}  // namespace fsi::oscillator
