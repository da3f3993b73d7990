// Scheme state: checkpoints restart bitwise identically, phase switches keep the interface
// values without a new initial exchange, bad input is reported clearly.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fsi/error.hpp"
#include "oscillator_run.hpp"

using namespace fsi::coupling;
using namespace fsi::coupling::testing;

namespace {

OscillatorParams params() {
  OscillatorParams p;
  p.m1 = 0.2;
  p.k12 = 8.0;
  p.x0 = {1.0, -0.5};
  return p;
}

// Counts the zero-length (initialisation) requests a participant gets.
class Counting : public Participant {
 public:
  explicit Counting(Participant& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  void start_advance(const fsi::AdvanceCommand& r, const InterfaceData& in) override {
    if (r.t1 == r.t0) ++init_calls;
    inner_.start_advance(r, in);
  }
  fsi::DoneReport finish_advance(InterfaceData& out) override { return inner_.finish_advance(out); }
  int init_calls = 0;

 private:
  Participant& inner_;
};

// Sends a NaN at its second window.
class Poisoned : public Participant {
 public:
  std::string name() const override { return "poisoned"; }
  void start_advance(const fsi::AdvanceCommand& r, const InterfaceData&) override { window_ = r.window; }
  fsi::DoneReport finish_advance(InterfaceData& out) override {
    out = InterfaceData({{"force", 3}}, 2);
    out.ids()[0] = 7;
    out.ids()[1] = 42;
    auto v = out.field("force");
    if (window_ == 1) v[4] = std::numeric_limits<double>::quiet_NaN();
    return {};
  }

 private:
  std::uint64_t window_ = 0;
};

}  // namespace

TEST(SchemeState, RestartFromCheckpointIsBitwiseIdentical) {
  const auto p = params();
  const int n = 30;
  const double dt = 0.05;
  for (const char* scheme : {"serial-implicit", "parallel-implicit", "serial-explicit"}) {
    for (const char* acc : {"iqn-ils", "aitken"}) {
      SchemeSettings s = implicit_settings(acc, 1e-9);
      s.extrapolation = std::string(acc) == "aitken" ? 1 : 0;
      OscillatorRun whole(p, scheme, s);
      std::vector<WindowStats> ref;
      for (int w = 0; w < 2 * n; ++w)
        ref.push_back(whole.coupling->run_window(w, w * dt, (w + 1) * dt, 0.0, dt / 3));

      std::string scheme_bytes, m1_bytes, m2_bytes;
      {
        OscillatorRun first_half(p, scheme, s);
        for (int w = 0; w < n; ++w) first_half.coupling->run_window(w, w * dt, (w + 1) * dt, 0.0, dt / 3);
        scheme_bytes = first_half.coupling->save();
        m1_bytes = first_half.mass1.mass().save();
        m2_bytes = first_half.mass2.mass().save();
      }
      OscillatorRun resumed(p, scheme, s);
      resumed.coupling->load(scheme_bytes);
      resumed.mass1.mass().load(m1_bytes);
      resumed.mass2.mass().load(m2_bytes);
      for (int w = n; w < 2 * n; ++w) {
        const auto st = resumed.coupling->run_window(w, w * dt, (w + 1) * dt, 0.0, dt / 3);
        EXPECT_EQ(st.iterations, ref[std::size_t(w)].iterations) << scheme << " " << acc << " " << w;
      }
      const auto a = whole.state(), b = resumed.state();
      for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(a.x[std::size_t(i)], b.x[std::size_t(i)]) << scheme << " " << acc;
        EXPECT_EQ(a.v[std::size_t(i)], b.v[std::size_t(i)]) << scheme << " " << acc;
      }
      EXPECT_EQ(whole.coupling->save(), resumed.coupling->save()) << scheme << " " << acc;
    }
  }
}

TEST(SchemeState, LoadRejectsStateOfAnotherScheme) {
  const auto p = params();
  OscillatorRun a(p, "serial-implicit", implicit_settings("iqn-ils"));
  a.coupling->run_window(0, 0.0, 0.1, 0.0, 0.0);
  OscillatorRun b(p, "parallel-implicit", implicit_settings("iqn-ils"));
  EXPECT_THROW(b.coupling->load(a.coupling->save()), fsi::UserError);
  OscillatorRun c(p, "serial-implicit", implicit_settings("aitken"));
  EXPECT_THROW(c.coupling->load(a.coupling->save()), fsi::UserError);
  EXPECT_THROW(c.coupling->load("garbage"), fsi::UserError);
}

// Schedule phases: explicit first, then implicit adopting the interface values; the
// participants see one initial exchange in all (three zero-length requests: second, first,
// second), and the implicit phase converges to the monolithic step from the phase's state.
TEST(SchemeState, PhaseSwitchAdoptsInterfaceWithoutNewInitialisation) {
  const auto p = params();
  fsi::oscillator::OscillatorParticipant m2(p, 2), m1(p, 1);
  Counting c2(m2), c1(m1);
  auto phase1 = make_scheme("serial-explicit", SchemeSettings{}, c2, c1);
  const double dt = 0.02;
  for (int w = 0; w < 10; ++w) phase1->run_window(w, w * dt, (w + 1) * dt, 0.0, 0.0);
  auto phase2 = make_scheme("serial-implicit", implicit_settings("iqn-ils"), c2, c1);
  phase2->adopt_interface(*phase1);
  EXPECT_TRUE(phase2->initialized());
  for (int w = 10; w < 20; ++w) {
    const auto st = phase2->run_window(w, w * dt, (w + 1) * dt, 0.0, 0.0);
    EXPECT_TRUE(st.converged);
    EXPECT_GE(st.iterations, 2);
  }
  EXPECT_EQ(c1.init_calls, 2);
  EXPECT_EQ(c2.init_calls, 1);
  ASSERT_EQ(phase2->last_second().fields().size(), 1u);
  ASSERT_EQ(phase2->last_second().size(), 1u);
  EXPECT_EQ(phase2->last_second().field(std::size_t(0))[0], m1.mass().position());
}

TEST(SchemeState, NanIsBlowUpNamingFieldAndPoint) {
  const auto p = params();
  Poisoned bad;
  fsi::oscillator::OscillatorParticipant m1(p, 1);
  auto s = make_scheme("parallel-explicit", SchemeSettings{}, bad, m1);
  // mass 1 reads "force" from a two-point set: it rejects that, so use an explicit check of
  // the scheme alone: the poisoned first participant is checked before mass 1 runs.
  try {
    s->run_window(0, 0.0, 0.1, 0.0, 0.0);
  } catch (const fsi::BlowUpError&) {
    FAIL() << "window 0 is clean";
  } catch (const fsi::UserError& e) {
    // mass 1 refuses the foreign data layout: fine, what matters is the next check.
  }
  Poisoned bad2;
  Poisoned other;
  auto t = make_scheme("serial-explicit", SchemeSettings{}, bad2, other);
  t->run_window(0, 0.0, 0.1, 0.0, 0.0);
  try {
    t->run_window(1, 0.1, 0.2, 0.0, 0.0);
    FAIL() << "NaN not detected";
  } catch (const fsi::BlowUpError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'force'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("point id 42"), std::string::npos) << msg;
    EXPECT_NE(msg.find("window 1"), std::string::npos) << msg;
  }
}

TEST(SchemeState, BadArgumentsAreUserErrors) {
  const auto p = params();
  fsi::oscillator::OscillatorParticipant m2(p, 2), m1(p, 1);
  EXPECT_THROW(make_scheme("serial-magic", SchemeSettings{}, m2, m1), fsi::UserError);
  SchemeSettings s;
  s.convergence.min_iterations = 5;
  s.convergence.max_iterations = 2;
  EXPECT_THROW(make_scheme("serial-implicit", s, m2, m1), fsi::UserError);
  auto ok = make_scheme("serial-implicit", SchemeSettings{}, m2, m1);
  EXPECT_THROW(ok->run_window(0, 1.0, 1.0, 0.0, 0.0), fsi::UserError);
  EXPECT_EQ(WindowStats::csv_columns().size(), WindowStats{}.csv_row().size());
}

namespace {
// Records the order of start/finish calls of a pair of participants.
class Logged : public Participant {
 public:
  Logged(Participant& inner, std::string tag, std::string& log)
      : inner_(inner), tag_(std::move(tag)), log_(log) {}
  std::string name() const override { return inner_.name(); }
  void start_advance(const fsi::AdvanceCommand& r, const InterfaceData& in) override {
    if (r.t1 > r.t0) log_ += "s" + tag_ + std::to_string(r.iteration) + " ";
    inner_.start_advance(r, in);
  }
  fsi::DoneReport finish_advance(InterfaceData& out) override {
    log_ += "f" + tag_ + " ";
    return inner_.finish_advance(out);
  }

 private:
  Participant& inner_;
  std::string tag_;
  std::string& log_;
};
}  // namespace

// Serial schemes run first then second; parallel ones start both before finishing either
// (so that network-backed participants compute at the same time).
TEST(SchemeState, CallOrderSerialVersusParallel) {
  const auto p = params();
  struct Case {
    const char* scheme;
    const char* expected;  // one window, explicit or first iteration of implicit
  };
  for (const Case c : {Case{"serial-explicit", "s10 f1 s20 f2 "}, Case{"parallel-explicit", "s10 s20 f1 f2 "},
                       Case{"serial-implicit", "s10 f1 s20 f2 s11 f1 s21 f2 "},
                       Case{"parallel-implicit", "s10 s20 f1 f2 s11 s21 f1 f2 "}}) {
    fsi::oscillator::OscillatorParticipant m2(p, 2), m1(p, 1);
    std::string log;
    Logged l2(m2, "1", log), l1(m1, "2", log);
    SchemeSettings s = implicit_settings("iqn-ils");
    s.convergence.min_iterations = 2;
    s.convergence.max_iterations = 2;
    s.continue_unconverged = true;
    auto scheme = make_scheme(c.scheme, s, l2, l1);
    scheme->initialize(0.0);
    log.clear();
    scheme->run_window(0, 0.0, 0.01, 0.0, 0.0);
    EXPECT_EQ(log, c.expected) << c.scheme;
  }
}
