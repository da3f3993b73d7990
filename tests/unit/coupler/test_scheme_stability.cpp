// Stability and iteration counts: a light mass on a stiff coupling spring (the added-mass
// analogue) makes explicit coupling blow up, which is detected with a clear message; implicit
// coupling with Aitken or IQN-ILS stays stable; IQN-ILS needs the fewest iterations.
#include <gtest/gtest.h>

#include <cstdio>

#include "fsi/error.hpp"
#include "oscillator_run.hpp"

using namespace fsi::coupling;
using namespace fsi::coupling::testing;

namespace {
OscillatorParams stiff() {
  OscillatorParams p;
  p.m1 = 0.01;  // kg, light second participant
  p.m2 = 1.0;
  p.k1 = 1.0;
  p.k12 = 100.0;  // N/m, stiff coupling spring: omega ~ 100 rad/s on mass 1
  p.k2 = 1.0;
  p.x0 = {1.0, 0.0};
  return p;
}
constexpr double kT = 2.0;  // s
constexpr int kWindows = 40;  // dt = 0.05 s: omega dt ~ 5 on mass 1
}  // namespace

TEST(SchemeStability, ExplicitBlowUpIsDetected) {
  for (const char* scheme : {"serial-explicit", "parallel-explicit"}) {
    try {
      run_oscillator(stiff(), scheme, SchemeSettings{}, kT, kWindows);
      FAIL() << scheme << " did not blow up";
    } catch (const fsi::BlowUpError& e) {
      const std::string msg = e.what();
      std::printf("%s: %s\n", scheme, msg.c_str());
      EXPECT_NE(msg.find("coupling blow-up in window"), std::string::npos);
      EXPECT_NE(msg.find(scheme), std::string::npos);
      EXPECT_NE(msg.find("implicit"), std::string::npos);
    }
  }
}

TEST(SchemeStability, ImplicitAitkenAndIqnStayStableAndIqnIsFastest) {
  const auto p = stiff();
  const OscillatorExact exact(p);
  const double e0 = exact.energy(exact.at(0.0));
  double it_constant = 0, it_aitken = 0, it_iqn = 0;
  for (const char* acc : {"constant", "aitken", "iqn-ils"}) {
    SchemeSettings s = implicit_settings(acc, 1e-8);
    s.acceleration.relaxation = std::string(acc) == "constant" ? 0.1 : 0.5;
    s.convergence.max_iterations = 500;
    const auto r = run_oscillator(p, "serial-implicit", s, kT, kWindows);
    const double it = mean_iterations(r);
    // The monolithic trapezoid conserves energy: so must the converged partitioned run.
    OscillatorState st = r.state;
    EXPECT_NEAR(exact.energy(st), e0, 1e-5 * e0) << acc;
    std::printf("serial-implicit %-8s mean iterations per window %.2f (max %d)\n", acc, it,
                [&] {
                  int m = 0;
                  for (const auto& w : r.stats) m = std::max(m, w.iterations);
                  return m;
                }());
    (std::string(acc) == "constant" ? it_constant : std::string(acc) == "aitken" ? it_aitken
                                                                                 : it_iqn) = it;
  }
  EXPECT_LT(it_iqn, it_aitken);
  EXPECT_LT(it_aitken, it_constant);
}

// Parallel-implicit: the fixed-point operator (x1, F) -> (x1', F') has Jacobian eigenvalues
// +-sqrt(serial factor), of both signs, so one relaxation factor (constant or Aitken) can only
// cope when the serial factor is below 1 (m1 = 0.1 kg here: ~0.6), and Aitken's secant factor
// oscillates between the two eigen-directions (slower than constant relaxation here; preCICE
// likewise recommends quasi-Newton for parallel schemes). IQN-ILS copes with both the moderate
// and the stiff case, with the fewest iterations.
TEST(SchemeStability, ParallelImplicitIterationCounts) {
  auto p = stiff();
  p.m1 = 0.1;
  double it_constant = 0, it_aitken = 0, it_iqn = 0;
  for (const char* acc : {"constant", "aitken", "iqn-ils"}) {
    SchemeSettings s = implicit_settings(acc, 1e-8);
    s.acceleration.relaxation = 0.7;
    s.convergence.max_iterations = 500;
    const auto r = run_oscillator(p, "parallel-implicit", s, kT, kWindows);
    std::printf("parallel-implicit (m1 = 0.1) %-8s mean iterations per window %.2f\n", acc,
                mean_iterations(r));
    (std::string(acc) == "constant" ? it_constant
     : std::string(acc) == "aitken" ? it_aitken
                                    : it_iqn) = mean_iterations(r);
  }
  EXPECT_LT(it_iqn, it_aitken);
  EXPECT_LT(it_iqn, it_constant);
  SchemeSettings s = implicit_settings("iqn-ils", 1e-8);
  const auto r = run_oscillator(stiff(), "parallel-implicit", s, kT, kWindows);
  std::printf("parallel-implicit (m1 = 0.01) iqn-ils mean iterations per window %.2f\n",
              mean_iterations(r));
  const OscillatorExact exact(stiff());
  EXPECT_NEAR(exact.energy(r.state), exact.energy(exact.at(0.0)), 1e-5);
}

// Plain iteration (no acceleration) diverges here: with blow-up detection off it runs into
// max_iterations and fails loudly, naming the window, residual and the remedies.
TEST(SchemeStability, NonConvergingWindowFailsLoudly) {
  SchemeSettings s = implicit_settings("none", 1e-8);
  s.convergence.max_iterations = 10;
  s.blowup_growth = 0.0;
  try {
    run_oscillator(stiff(), "serial-implicit", s, kT, kWindows);
    FAIL() << "no error";
  } catch (const ConvergenceError& e) {
    const std::string msg = e.what();
    std::printf("%s\n", msg.c_str());
    EXPECT_NE(msg.find("did not converge in max_iterations = 10"), std::string::npos);
    EXPECT_NE(msg.find("window 0"), std::string::npos);
    EXPECT_NE(msg.find("position"), std::string::npos);
  }
  // ... unless told to continue: windows are flagged unconverged.
  s.continue_unconverged = true;
  s.convergence.max_iterations = 3;
  auto p = stiff();
  p.k12 = 5.0;  // keep values finite over the short run
  const auto r = run_oscillator(p, "serial-implicit", s, 0.2, 4);
  for (const auto& w : r.stats) {
    EXPECT_FALSE(w.converged);
    EXPECT_EQ(w.iterations, 3);
  }
}

// A diverging implicit iteration is a blow-up too (detected within the window).
TEST(SchemeStability, DivergingIterationIsBlowUp) {
  SchemeSettings s = implicit_settings("none", 1e-8);
  s.convergence.max_iterations = 100;
  EXPECT_THROW(run_oscillator(stiff(), "serial-implicit", s, kT, kWindows), fsi::BlowUpError);
}

// Linear extrapolation of the initial guess starts each window O(dt^2) closer to the fixed
// point than the last values (O(dt)): constant relaxation (linear convergence) needs fewer
// iterations. Aitken and IQN-ILS solve this scalar linear fixed point exactly after one secant
// step whatever the start, so their counts must simply not grow.
TEST(SchemeStability, ExtrapolationSavesIterations) {
  auto p = stiff();
  p.m1 = 0.1;
  for (const char* acc : {"constant", "aitken", "iqn-ils"}) {
    double it[2] = {0, 0};
    for (int e : {0, 1}) {
      SchemeSettings s = implicit_settings(acc, 1e-8);
      s.acceleration.relaxation = 0.5;
      s.convergence.max_iterations = 500;
      s.extrapolation = e;
      it[e] = mean_iterations(run_oscillator(p, "serial-implicit", s, kT, 4 * kWindows));
    }
    std::printf("serial-implicit %-8s mean iterations: extrapolation 0: %.2f, 1: %.2f\n", acc,
                it[0], it[1]);
    if (std::string(acc) == "constant") {
      EXPECT_LT(it[1], it[0]) << acc;
    } else {
      EXPECT_LE(it[1], it[0]) << acc;
    }
  }
}
