// The exact modal solution of the two-mass oscillator and the monolithic trapezoid reference.
#include <gtest/gtest.h>

#include <cmath>

#include "oscillator/exact.hpp"
#include "fsi/error.hpp"

using fsi::oscillator::OscillatorExact;
using fsi::oscillator::OscillatorParams;

namespace {
OscillatorParams params() {
  OscillatorParams p;
  p.m1 = 1.0;
  p.m2 = 2.0;
  p.k1 = 3.0;
  p.k12 = 1.5;
  p.k2 = 0.5;
  p.x0 = {0.7, -0.2};
  p.v0 = {0.1, 0.4};
  return p;
}
}  // namespace

// Initial conditions are met and M x'' + K x = 0 holds (x'' by a central difference,
// truncation ~ h^2 omega^4 |x| / 12 ~ 3e-8, round-off ~ eps |x| / h^2 ~ 2e-8 for h = 1e-4).
TEST(OscillatorExact, SatisfiesEquationsAndInitialConditions) {
  const OscillatorParams p = params();
  const OscillatorExact exact(p);
  const auto s0 = exact.at(0.0);
  EXPECT_NEAR(s0.x[0], p.x0[0], 1e-14);
  EXPECT_NEAR(s0.x[1], p.x0[1], 1e-14);
  EXPECT_NEAR(s0.v[0], p.v0[0], 1e-14);
  EXPECT_NEAR(s0.v[1], p.v0[1], 1e-14);
  const double h = 1e-4;
  for (double t : {0.3, 1.7, 5.2}) {
    const auto m = exact.at(t - h), c = exact.at(t), q = exact.at(t + h);
    const double a1 = (m.x[0] - 2 * c.x[0] + q.x[0]) / (h * h);
    const double a2 = (m.x[1] - 2 * c.x[1] + q.x[1]) / (h * h);
    EXPECT_NEAR(p.m1 * a1 + (p.k1 + p.k12) * c.x[0] - p.k12 * c.x[1], 0.0, 1e-6);
    EXPECT_NEAR(p.m2 * a2 - p.k12 * c.x[0] + (p.k2 + p.k12) * c.x[1], 0.0, 1e-6);
    // velocity = dx/dt (central difference)
    EXPECT_NEAR((q.x[0] - m.x[0]) / (2 * h), c.v[0], 1e-6);
  }
  EXPECT_NEAR(exact.energy(exact.at(9.0)), exact.energy(s0), 1e-12);
}

// Symmetric case with known frequencies: m = k = 1 everywhere gives omega = 1 and sqrt(3).
TEST(OscillatorExact, KnownFrequencies) {
  OscillatorParams p;
  const OscillatorExact exact(p);
  EXPECT_NEAR(exact.omega()[0], 1.0, 1e-14);
  EXPECT_NEAR(exact.omega()[1], std::sqrt(3.0), 1e-14);
}

// The monolithic trapezoid is 2nd order and conserves the discrete energy (exactly for a
// linear system: the trapezoid rule is symplectic-like on quadratic invariants).
TEST(OscillatorExact, TrapezoidSecondOrder) {
  const OscillatorParams p = params();
  const OscillatorExact exact(p);
  const double T = 4.0;
  double prev = 0.0;
  for (int n : {40, 80, 160}) {
    const auto s = fsi::oscillator::oscillator_trapezoid(p, T, n);
    const auto e = exact.at(T);
    const double err = std::hypot(s.x[0] - e.x[0], s.x[1] - e.x[1]);
    if (prev > 0.0) {
      EXPECT_NEAR(std::log2(prev / err), 2.0, 0.05);
    }
    prev = err;
    EXPECT_NEAR(exact.energy(s), exact.energy(exact.at(0.0)), 1e-12);
  }
}

TEST(OscillatorExact, RejectsNonPositiveParameters) {
  OscillatorParams p;
  p.k12 = 0.0;
  EXPECT_THROW(OscillatorExact{p}, fsi::UserError);
}
