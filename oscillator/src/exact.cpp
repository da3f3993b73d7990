#include "oscillator/exact.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "fsi/error.hpp"

namespace fsi::oscillator {
namespace {

Eigen::Matrix2d mass_matrix(const OscillatorParams& p) {
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  m(0, 0) = p.m1;
  m(1, 1) = p.m2;
  return m;
}

Eigen::Matrix2d stiffness_matrix(const OscillatorParams& p) {
  Eigen::Matrix2d k;
  k << p.k1 + p.k12, -p.k12, -p.k12, p.k2 + p.k12;
  return k;
}

void check(const OscillatorParams& p) {
  if (!(p.m1 > 0 && p.m2 > 0 && p.k1 > 0 && p.k12 > 0 && p.k2 > 0))
    throw UserError("oscillator: masses and spring stiffnesses must all be > 0");
}

}  // namespace

OscillatorExact::OscillatorExact(const OscillatorParams& p) : p_(p) {
  check(p);
  const Eigen::Matrix2d m = mass_matrix(p);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(stiffness_matrix(p), m);
  // Eigen normalises the eigenvectors so that Phi^T M Phi = I.
  const Eigen::Matrix2d phi = es.eigenvectors();
  const Eigen::Vector2d x0(p.x0[0], p.x0[1]);
  const Eigen::Vector2d v0(p.v0[0], p.v0[1]);
  const Eigen::Vector2d q0 = phi.transpose() * m * x0;
  const Eigen::Vector2d qd0 = phi.transpose() * m * v0;
  for (int i = 0; i < 2; ++i) {
    omega_[std::size_t(i)] = std::sqrt(es.eigenvalues()(i));
    q0_[std::size_t(i)] = q0(i);
    qd0_[std::size_t(i)] = qd0(i);
    for (int j = 0; j < 2; ++j) phi_[std::size_t(i)][std::size_t(j)] = phi(i, j);
  }
}

OscillatorState OscillatorExact::at(double t) const {
  OscillatorState s;
  for (std::size_t mode = 0; mode < 2; ++mode) {
    const double w = omega_[mode];
    const double q = q0_[mode] * std::cos(w * t) + qd0_[mode] / w * std::sin(w * t);
    const double qd = -q0_[mode] * w * std::sin(w * t) + qd0_[mode] * std::cos(w * t);
    for (std::size_t dof = 0; dof < 2; ++dof) {
      s.x[dof] += phi_[dof][mode] * q;
      s.v[dof] += phi_[dof][mode] * qd;
    }
  }
  return s;
}

double OscillatorExact::energy(const OscillatorState& s) const {
  const double kinetic = 0.5 * (p_.m1 * s.v[0] * s.v[0] + p_.m2 * s.v[1] * s.v[1]);
  const double d12 = s.x[1] - s.x[0];
  const double potential =
      0.5 * (p_.k1 * s.x[0] * s.x[0] + p_.k12 * d12 * d12 + p_.k2 * s.x[1] * s.x[1]);
  return kinetic + potential;
}

OscillatorState oscillator_trapezoid(const OscillatorParams& p, double t_end, int steps) {
  check(p);
  // Newmark average acceleration: (M + dt^2/4 K) a1 = -K (x0 + dt v0 + dt^2/4 a0),
  // v1 = v0 + dt/2 (a0 + a1), x1 = x0 + dt v0 + dt^2/4 (a0 + a1).
  const Eigen::Matrix2d m = mass_matrix(p);
  const Eigen::Matrix2d k = stiffness_matrix(p);
  const double dt = t_end / steps;
  const Eigen::Matrix2d lhs = m + 0.25 * dt * dt * k;
  const auto solver = lhs.partialPivLu();
  Eigen::Vector2d x(p.x0[0], p.x0[1]);
  Eigen::Vector2d v(p.v0[0], p.v0[1]);
  Eigen::Vector2d a = m.partialPivLu().solve(-k * x);
  for (int n = 0; n < steps; ++n) {
    const Eigen::Vector2d predictor = x + dt * v + 0.25 * dt * dt * a;
    const Eigen::Vector2d a1 = solver.solve(-k * predictor);
    x = predictor + 0.25 * dt * dt * a1;
    v = v + 0.5 * dt * (a + a1);
    a = a1;
  }
  return {{x(0), x(1)}, {v(0), v(1)}};
}

}  // namespace fsi::oscillator
