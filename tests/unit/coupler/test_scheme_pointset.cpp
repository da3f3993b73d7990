// Point sets that change size (cracks create new surface) and run_to. Two stateless linear
// participants: first sends f = -2 x + 1 per point, second sends x = 1.5 f + c_w with
// c_w = 0.1 + 0.05 w in window w, so the coupled fixed point is x* = (1.5 + c_w) / 4,
// f* = 1 - 2 x* at every point, and plain iteration diverges (factor -3): the acceleration is
// needed in every window, also right after the point set changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "coupler/scheme.hpp"
#include "fsi/error.hpp"

using namespace fsi::coupling;

namespace {

// Appends (or resets to zero) a field of `components` values per point; returns its values.
std::span<double> add_field(InterfaceData& d, const std::string& name, int components) {
  std::vector<fsi::FieldSpec> specs = d.fields();
  InterfaceData copy = d;
  if (d.field_index(name) < 0) specs.push_back({name, components});
  d.set_fields(specs);
  d.resize(copy.size());
  std::copy(copy.ids().begin(), copy.ids().end(), d.ids().begin());
  for (std::size_t f = 0; f < copy.fields().size(); ++f)
    if (copy.fields()[f].name != name) std::copy(copy.field(f).begin(), copy.field(f).end(), d.field(f).begin());
  return d.field(name);
}

fsi::DoneReport one_substep() {
  fsi::DoneReport r;
  r.substeps = 1;
  return r;
}

class LinearFirst : public Participant {
 public:
  std::string name() const override { return "linear-first"; }
  void start_advance(const fsi::AdvanceCommand&, const InterfaceData& in) override {
    in_ = &in;
  }
  fsi::DoneReport finish_advance(InterfaceData& out) override {
    out = InterfaceData({{"f", 1}}, in_->size());
    std::copy(in_->ids().begin(), in_->ids().end(), out.ids().begin());
    auto f = out.field("f");
    const int xi = in_->field_index("x");
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = xi >= 0 ? -2.0 * in_->field(std::size_t(xi))[i] + 1.0 : 0.0;
    return one_substep();
  }

 private:
  const InterfaceData* in_ = nullptr;
};

class LinearSecond : public Participant {
 public:
  std::string name() const override { return "linear-second"; }
  void start_advance(const fsi::AdvanceCommand& r, const InterfaceData& in) override {
    in_ = &in;
    points_ = r.window >= 3 ? 3 : 2;  // the point set grows at window 3
    c_ = 0.1 + 0.05 * double(r.window);
  }
  fsi::DoneReport finish_advance(InterfaceData& out) override {
    out = InterfaceData({{"x", 1}}, points_);
    for (std::size_t i = 0; i < points_; ++i) out.ids()[i] = std::int64_t(10 + i);
    auto x = out.field("x");
    const int fi_index = in_->field_index("f");
    std::span<const double> f;
    if (fi_index >= 0) f = in_->field(std::size_t(fi_index));
    double mean = 0.0;
    if (!f.empty()) {
      for (double v : f) mean += v;
      mean /= double(f.size());
    }
    for (std::size_t i = 0; i < points_; ++i) {
      const double fi = f.size() == points_ ? f[i] : mean;
      x[i] = 1.5 * fi + c_;
    }
    return one_substep();
  }

 private:
  const InterfaceData* in_ = nullptr;
  std::size_t points_ = 2;
  double c_ = 0.1;
};

}  // namespace

TEST(SchemePointSet, GrowingPointSetRestartsTheAcceleration) {
  // (Aitken with parallel-implicit cannot handle Jacobian eigenvalues +-sqrt(3): not tried.)
  struct Case {
    const char* scheme;
    const char* acc;
  };
  for (const Case k : {Case{"serial-implicit", "aitken"}, Case{"serial-implicit", "iqn-ils"},
                       Case{"parallel-implicit", "iqn-ils"}}) {
    {
      const char* scheme = k.scheme;
      const char* acc = k.acc;
      LinearFirst first;
      LinearSecond second;
      SchemeSettings s;
      s.acceleration.method = acc;
      s.convergence.relative_limit = 1e-12;
      s.convergence.max_iterations = 30;
      auto c = make_scheme(scheme, s, first, second);
      const auto stats = c->run_to(0.0, 0.6, 0.1);
      ASSERT_EQ(stats.size(), 6u);
      for (const auto& w : stats) EXPECT_TRUE(w.converged) << scheme << " " << acc;
      ASSERT_EQ(c->last_second().size(), 3u);
      const double x_star = (1.5 + 0.1 + 0.05 * 5) / 4.0;
      for (double x : c->last_second().field(std::size_t(0))) EXPECT_NEAR(x, x_star, 1e-10);
      for (double f : c->last_first().field(std::size_t(0))) EXPECT_NEAR(f, 1.0 - 2.0 * x_star, 1e-10);
      for (const auto& w : stats) EXPECT_GE(w.iterations, 2);
      std::printf("%s %s iterations per window:", scheme, acc);
      for (const auto& w : stats) std::printf(" %d", w.iterations);
      std::printf("\n");
    }
  }
}

TEST(SchemePointSet, RunToShortensTheLastWindow) {
  LinearFirst first;
  LinearSecond second;
  SchemeSettings s;
  s.acceleration.method = "iqn-ils";
  auto c = make_scheme("serial-implicit", s, first, second);
  const auto stats = c->run_to(0.0, 0.25, 0.1);
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_DOUBLE_EQ(stats[2].t0, 0.2);
  EXPECT_DOUBLE_EQ(stats[2].t1, 0.25);
  EXPECT_EQ(stats[1].window, 1);
}

namespace {
// LinearSecond plus a field "noise" that changes at every call (like marker normals that
// wobble with each iteration's load): iterating on it can never converge.
class NoisySecond : public Participant {
 public:
  std::string name() const override { return "noisy-second"; }
  void start_advance(const fsi::AdvanceCommand& r, const InterfaceData& in) override {
    inner_.start_advance(r, in);
  }
  fsi::DoneReport finish_advance(InterfaceData& out) override {
    const fsi::DoneReport res = inner_.finish_advance(out);
    auto noise = add_field(out, "noise", 1);
    ++calls_;
    for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = std::sin(double(calls_ + i));
    return res;
  }
  int calls() const { return calls_; }

 private:
  LinearSecond inner_;
  int calls_ = 0;
};
}  // namespace

TEST(SchemePointSet, OnlyAcceleratedFieldsAreIteratedOn) {
  for (const char* scheme : {"serial-implicit", "parallel-implicit"}) {
    LinearFirst first;
    NoisySecond second;
    SchemeSettings s;
    s.acceleration.method = "iqn-ils";
    s.convergence.relative_limit = 1e-12;
    s.convergence.max_iterations = 30;
    s.accelerated_fields = {"x", "f"};
    if (std::string(scheme) == "serial-implicit") s.accelerated_fields = {"x"};
    auto c = make_scheme(scheme, s, first, second);
    const auto stats = c->run_to(0.0, 0.3, 0.1);
    for (const auto& w : stats) EXPECT_TRUE(w.converged) << scheme;
    // The pass-through field holds the latest output, unchanged by the acceleration.
    ASSERT_GE(c->last_second().field_index("noise"), 0);
    EXPECT_DOUBLE_EQ(c->last_second().field("noise")[0], std::sin(double(second.calls())));
    const double x_star = (1.5 + 0.1 + 0.05 * 2) / 4.0;
    ASSERT_GE(c->last_second().field_index("x"), 0);
    EXPECT_NEAR(c->last_second().field("x")[0], x_star, 1e-10) << scheme;
  }
  // Iterating on every field, the noise never converges: a loud failure naming it.
  LinearFirst first;
  NoisySecond second;
  SchemeSettings s;
  s.convergence.max_iterations = 8;
  auto all = make_scheme("serial-implicit", s, first, second);
  try {
    all->run_to(0.0, 0.1, 0.1);
    FAIL() << "no error";
  } catch (const ConvergenceError& e) {
    EXPECT_NE(std::string(e.what()).find("'noise'"), std::string::npos) << e.what();
  }
  // A typo in the list is a UserError naming the fields that are sent.
  LinearFirst f2;
  NoisySecond s2;
  s.accelerated_fields = {"positon"};
  auto typo = make_scheme("serial-implicit", s, f2, s2);
  try {
    typo->run_to(0.0, 0.1, 0.1);
    FAIL() << "no error";
  } catch (const fsi::UserError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'positon'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("x, noise"), std::string::npos) << msg;
  }
}
