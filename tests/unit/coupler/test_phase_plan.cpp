// The schedule's steady phase end: the validation of steady_metric, bring_forward's moved starts
// (on window edges), and SteadyWatch's test over a span, also across a save and load.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "coupler/coupler_schema.hpp"
#include "coupler/phase_plan.hpp"
#include "coupler/steady_watch.hpp"
#include "fsi/error.hpp"

namespace fsi::coupling {
namespace {

const std::string kScene = R"([run]
end_time = 1.0
[[participant]]
name = "fluid"
program = "fsi-fluid"
[[participant]]
name = "solid"
program = "fsi-solid"
[coupling]
scheme = "serial-explicit"
window = 0.01
[[schedule]]
start = 0.0
name = "rigid"
steady_metric = "fluid.permeability"
steady_tolerance = 1e-3
steady_span = 0.1
[[schedule]]
start = 0.5
name = "elastic"
[[schedule]]
start = 0.7
name = "fracture"
)";

std::vector<Phase> phases_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  auto scene = config::Scene::parse(text, "scene.toml", sets);
  scene.validate(coupler_schema(), {"*"});
  return make_phases(scene);
}

TEST(PhasePlan, SteadyMetricNamesParticipantAndKey) {
  const auto phases = phases_of(kScene);
  ASSERT_EQ(phases.size(), 3u);
  EXPECT_EQ(phases[0].steady.participant, "fluid");
  EXPECT_EQ(phases[0].steady.key, "permeability");
  EXPECT_DOUBLE_EQ(phases[0].steady.tolerance, 1e-3);
  EXPECT_DOUBLE_EQ(phases[0].steady.span, 0.1);
  EXPECT_TRUE(phases[1].steady.participant.empty()) << "a later phase does not inherit the steady end";
}

TEST(PhasePlan, SteadyMetricErrorsNameTheKeyAndLine) {
  const auto message = [](const std::vector<std::string>& sets) {
    try {
      phases_of(kScene, sets);
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string unknown = message({"schedule[0].steady_metric=ocean.permeability"});
  EXPECT_NE(unknown.find("steady_metric"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("scene.toml"), std::string::npos) << unknown;
  const std::string no_key = message({"schedule[0].steady_metric=fluid."});
  EXPECT_NE(no_key.find("steady_metric"), std::string::npos) << no_key;
  const std::string no_span = message({"schedule[0].steady_span=0.0"});
  EXPECT_NE(no_span.find("steady_span"), std::string::npos) << no_span;
}

TEST(PhasePlan, BringForwardKeepsLaterPhasesOnWindowEdges) {
  auto phases = phases_of(kScene);
  double t_end = 1.0;
  const double t = 23 * 0.01;  // a window edge
  const double saved = bring_forward(phases, 0, t, t_end, 0.01, false);
  EXPECT_DOUBLE_EQ(saved, 0.27);
  EXPECT_EQ(phases[1].start, 23 * 0.01) << "exactly the window edge the fixed windows compute";
  EXPECT_EQ(phases[2].start, 43 * 0.01);
  EXPECT_EQ(t_end, 73 * 0.01);
  EXPECT_EQ(phase_at(phases, t), 1u);
  EXPECT_EQ(phase_at(phases, 42 * 0.01), 1u);
  EXPECT_EQ(phase_at(phases, 43 * 0.01), 2u);
  // The last phase ending steady ends the run.
  double end2 = t_end;
  EXPECT_DOUBLE_EQ(bring_forward(phases, 2, 0.6, end2, 0.01, false), 0.13);
  EXPECT_DOUBLE_EQ(end2, 0.6);
  // Past the next start (the configured start came first): nothing moves.
  double end3 = 1.0;
  auto fresh = phases_of(kScene);
  EXPECT_EQ(bring_forward(fresh, 0, 0.5, end3, 0.01, false), 0.0);
  EXPECT_EQ(fresh[1].start, 0.5);
  EXPECT_EQ(end3, 1.0);
}

TEST(SteadyWatch, SteadyOnlyAfterASpanAndWithinTolerance) {
  SteadyWatch w;
  w.reset(12);
  const double dt = 0.01, span = 0.1, tol = 1e-3, eps = 1e-12;
  // k(t) = 1 + e^{-t/τ}, τ = span = 0.1: the change over a span, e^{-t/τ}(e − 1), falls to
  // 1e-3 (1 + e^{-t/τ}) at t = τ ln((e − 1 − tol)/tol) ≈ 0.7448.
  const double tau = 0.1;
  const double t_expected = tau * std::log((std::exp(1.0) - 1.0 - tol) / tol);
  int first = -1;
  for (int n = 1; n <= 100 && first < 0; ++n) {
    const double t = n * dt;
    if (w.add(t, 1.0 + std::exp(-t / tau), span, tol, eps)) first = n;
    if (n < 11) {
      EXPECT_TRUE(std::isnan(w.last_change())) << "no value a span back at window " << n;
    }
  }
  ASSERT_GT(first, 0);
  EXPECT_GE(first * dt, t_expected) << "not before the analytic time";
  EXPECT_LT(first * dt, t_expected + dt) << "at the first window edge past it";
  EXPECT_LE(w.last_change(), tol);
}

TEST(SteadyWatch, SaveAndLoadContinueTheSameDecisions) {
  SteadyWatch a, b;
  a.reset(12);
  const auto value = [](int n) { return 2.0 + std::exp(-0.05 * n) + 1e-3 * std::sin(double(n)); };
  for (int n = 1; n <= 40; ++n) a.add(n * 0.01, value(n), 0.1, 1e-3, 1e-12);
  b.load(a.save());
  for (int n = 41; n <= 200; ++n) {
    const bool sa = a.add(n * 0.01, value(n), 0.1, 1e-3, 1e-12);
    const bool sb = b.add(n * 0.01, value(n), 0.1, 1e-3, 1e-12);
    ASSERT_EQ(sa, sb) << n;
    ASSERT_EQ(a.last_change(), b.last_change()) << n;
  }
  EXPECT_THROW(b.load("steady 2 5 0x1p+0"), UserError);
}

TEST(SteadyWatch, ATransientThatReturnsIsNotSteady) {
  // A bump of 10% inside the span whose ends agree: the two ends alone would call it steady.
  SteadyWatch w;
  w.reset(8);
  const auto value = [](int n) { return n >= 3 && n <= 5 ? 1.1 : 1.0; };
  for (int n = 1; n <= 8; ++n) EXPECT_FALSE(w.add(n * 0.01, value(n), 0.05, 1e-3, 1e-12)) << n;
  EXPECT_NEAR(w.last_change(), 0.1, 1e-12);
  // Once the bump has left the span (windows 6..11 are flat): steady.
  bool steady = false;
  for (int n = 9; n <= 11; ++n) steady = w.add(n * 0.01, value(n), 0.05, 1e-3, 1e-12);
  EXPECT_TRUE(steady);
}

TEST(SteadyWatch, NonFiniteValueIsNeverSteady) {
  SteadyWatch w;
  w.reset(4);
  for (int n = 1; n <= 10; ++n) EXPECT_FALSE(w.add(n * 0.01, std::nan(""), 0.02, 1e-3, 1e-12));
  // A NaN as the span's oldest value (the run's first exchange): not steady until it has left.
  w.reset(4);
  EXPECT_FALSE(w.add(0.01, std::nan(""), 0.02, 1e-3, 1e-12));
  EXPECT_FALSE(w.add(0.02, 1.0, 0.02, 1e-3, 1e-12));
  EXPECT_FALSE(w.add(0.03, 1.0, 0.02, 1e-3, 1e-12)) << "the reference (t = 0.01) is NaN";
  EXPECT_TRUE(w.add(0.04, 1.0, 0.02, 1e-3, 1e-12));
}

}  // namespace
}  // namespace fsi::coupling
