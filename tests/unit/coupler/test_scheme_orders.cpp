// Partitioned oscillator: implicit schemes reproduce the monolithic trapezoid solution (the
// converged fixed point solves the same equations) and hence its 2nd order; explicit schemes
// lag one partner by a window and are 1st order; sub-cycling takes the requested substeps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "oscillator_run.hpp"

using namespace fsi::coupling;
using namespace fsi::coupling::testing;

namespace {
OscillatorParams params() {
  OscillatorParams p;
  p.m1 = 1.0;
  p.m2 = 1.5;
  p.k1 = 1.0;
  p.k12 = 2.0;
  p.k2 = 0.5;
  p.x0 = {1.0, 0.0};
  p.v0 = {0.0, 0.3};
  return p;
}
constexpr double kT = 4.0;  // s
}  // namespace

// Converged implicit coupling = monolithic trapezoid to the iteration tolerance (1e-12
// relative; round-off over 160 windows stays below 1e-10).
TEST(SchemeOrder, ImplicitEqualsMonolithicTrapezoid) {
  const auto p = params();
  for (const char* scheme : {"serial-implicit", "parallel-implicit"}) {
    for (const char* acc : {"constant", "aitken", "iqn-ils"}) {
      for (int extrapolation : {0, 1}) {
        for (int n : {40, 80}) {
          SchemeSettings s = implicit_settings(acc);
          s.extrapolation = extrapolation;
          const auto r = run_oscillator(p, scheme, s, kT, n);
          const auto m = oscillator_trapezoid(p, kT, n);
          const std::string what = std::string(scheme) + " " + acc + " extrapolation " +
                                   std::to_string(extrapolation) + " n " + std::to_string(n);
          EXPECT_NEAR(r.state.x[0], m.x[0], 1e-10) << what;
          EXPECT_NEAR(r.state.x[1], m.x[1], 1e-10) << what;
          EXPECT_NEAR(r.state.v[0], m.v[0], 1e-10) << what;
        }
      }
    }
  }
}

// Error against the exact modal solution over three window sizes: observed order ~2 for
// implicit, ~1 for explicit (tolerances: the asymptotic regime at these sizes, checked to be
// within 0.1 of the theoretical order).
TEST(SchemeOrder, ObservedOrders) {
  const auto p = params();
  struct Case {
    const char* scheme;
    double order;
  };
  for (const Case c : {Case{"serial-implicit", 2.0}, Case{"parallel-implicit", 2.0},
                       Case{"serial-explicit", 1.0}, Case{"parallel-explicit", 1.0}}) {
    std::vector<double> err;
    for (int n : {160, 320, 640}) {
      const auto r = run_oscillator(p, c.scheme, implicit_settings("iqn-ils"), kT, n);
      err.push_back(r.max_error);
    }
    const double o1 = std::log2(err[0] / err[1]);
    const double o2 = std::log2(err[1] / err[2]);
    std::printf("%-18s errors %.3e %.3e %.3e  orders %.3f %.3f\n", c.scheme, err[0], err[1], err[2],
                o1, o2);
    EXPECT_NEAR(o1, c.order, 0.1) << c.scheme;
    EXPECT_NEAR(o2, c.order, 0.1) << c.scheme;
  }
}

// Sub-cycling: each participant takes exactly k substeps per window and iteration, and with a
// weak coupling spring (k12 = 1e-3 << k1, k2) the error is that of the monolithic trapezoid with the
// substep size (the partner's interpolation error is O(k12 dt^2), negligible here).
TEST(SchemeOrder, SubcyclingStepsAndError) {
  auto p = params();
  p.k12 = 0.001;
  const int n = 40;
  const int k = 4;
  const auto sub = run_oscillator(p, "serial-implicit", implicit_settings("iqn-ils"), kT, n, k, k);
  for (const auto& s : sub.stats) {
    EXPECT_EQ(s.first.substeps, k);
    EXPECT_EQ(s.second.substeps, k);
    EXPECT_EQ(s.second.substeps_total, std::int64_t(k) * s.iterations);
  }
  const OscillatorExact exact(p);
  const auto e = exact.at(kT);
  const auto mono_fine = oscillator_trapezoid(p, kT, n * k);
  const auto mono_coarse = oscillator_trapezoid(p, kT, n);
  const double err_sub = std::abs(sub.state.x[0] - e.x[0]);
  const double err_fine = std::abs(mono_fine.x[0] - e.x[0]);
  const double err_coarse = std::abs(mono_coarse.x[0] - e.x[0]);
  std::printf("sub-cycling k=%d: error %.3e, monolithic dt/k %.3e, monolithic dt %.3e\n", k,
              err_sub, err_fine, err_coarse);
  EXPECT_NEAR(err_sub, err_fine, 0.05 * err_fine);  // measured: 1 % apart
  EXPECT_LT(err_sub, err_coarse / (0.5 * k * k));
  // Order 2 in the window size is kept with sub-cycling (strong coupling again).
  p = params();
  std::vector<double> err;
  for (int m : {80, 160, 320})
    err.push_back(run_oscillator(p, "serial-implicit", implicit_settings("iqn-ils"), kT, m, 1, k)
                      .max_error);
  EXPECT_NEAR(std::log2(err[1] / err[2]), 2.0, 0.1);
}
