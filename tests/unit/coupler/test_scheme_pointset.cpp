// Point sets that change size (cracks create new surface) and run_to. Two stateless linear
// participants: first sends f = -2 x + 1 per point, second sends x = 1.5 f + c_w with
// c_w = 0.1 + 0.05 w in window w, so the coupled fixed point is x* = (1.5 + c_w) / 4,
// f* = 1 - 2 x* at every point, and plain iteration diverges (factor -3): the acceleration is
// needed in every window, also right after the point set changed.
#include <gtest/gtest.h>

#include <cmath>

#include "coupler/scheme.hpp"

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
