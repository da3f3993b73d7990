// Point sets that change size (cracks create new surface) and run_to. Two stateless linear
// participants: first sends f = -2 x + 1 per point, second sends x = 1.5 f + c_w with
// c_w = 0.1 + 0.05 w in window w, so the coupled fixed point is x* = (1.5 + c_w) / 4,
// f* = 1 - 2 x* at every point, and plain iteration diverges (factor -3): the acceleration is
// needed in every window, also right after the point set changed.
#include <gtest/gtest.h>

#include <cmath>

#include "coupler/scheme.hpp"
#include "fsi/error.hpp"

using namespace fsi::coupling;

namespace {

class LinearFirst : public Participant {
 public:
  std::string name() const override { return "linear-first"; }
  void start_advance(const WindowRequest&, const InterfaceData& in) override {
    in_ = &in;
  }
  WindowResult finish_advance(InterfaceData& out) override {
    out = InterfaceData{};
    out.ids = in_->ids;
    auto f = out.add_field("f", 1);
    const InterfaceField* x = in_->find("x");
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = x ? -2.0 * x->values[i] + 1.0 : 0.0;
    return {0.0, 1, 0.0};
  }

 private:
  const InterfaceData* in_ = nullptr;
};

class LinearSecond : public Participant {
 public:
  std::string name() const override { return "linear-second"; }
  void start_advance(const WindowRequest& r, const InterfaceData& in) override {
    in_ = &in;
    points_ = r.window >= 3 ? 3 : 2;  // the point set grows at window 3
    c_ = 0.1 + 0.05 * double(r.window);
  }
  WindowResult finish_advance(InterfaceData& out) override {
    out = InterfaceData{};
    for (std::size_t i = 0; i < points_; ++i) out.ids.push_back(std::int64_t(10 + i));
    auto x = out.add_field("x", 1);
    const InterfaceField* f = in_->find("f");
    double mean = 0.0;
    if (f && !f->values.empty()) {
      for (double v : f->values) mean += v;
      mean /= double(f->values.size());
    }
    for (std::size_t i = 0; i < points_; ++i) {
      const double fi = f && f->values.size() == points_ ? f->values[i] : mean;
      x[i] = 1.5 * fi + c_;
    }
    return {0.0, 1, 0.0};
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
      for (double x : c->last_second().fields[0].values) EXPECT_NEAR(x, x_star, 1e-10);
      for (double f : c->last_first().fields[0].values) EXPECT_NEAR(f, 1.0 - 2.0 * x_star, 1e-10);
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
  void start_advance(const WindowRequest& r, const InterfaceData& in) override {
    inner_.start_advance(r, in);
  }
  WindowResult finish_advance(InterfaceData& out) override {
    const WindowResult res = inner_.finish_advance(out);
    auto noise = out.add_field("noise", 1);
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
    const InterfaceField* noise = c->last_second().find("noise");
    ASSERT_NE(noise, nullptr);
    EXPECT_DOUBLE_EQ(noise->values[0], std::sin(double(second.calls())));
    const double x_star = (1.5 + 0.1 + 0.05 * 2) / 4.0;
    EXPECT_NEAR(c->last_second().find("x")->values[0], x_star, 1e-10) << scheme;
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
