// Accelerations on linear fixed-point problems H(x) = A x + b, whose fixed point x* solves
// (I - A) x* = b exactly, so every claim below has an independent reference.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "coupler/acceleration.hpp"
#include "fsi/error.hpp"

using namespace fsi::coupling;

namespace {

template <class V>
std::span<const double> cs(const V& v) {
  return {v.data(), std::size_t(v.size())};
}
template <class V>
std::span<double> ms(V& v) {
  return {v.data(), std::size_t(v.size())};
}

struct Linear {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::VectorXd fixed_point() const {
    return (Eigen::MatrixXd::Identity(A.rows(), A.cols()) - A).partialPivLu().solve(b);
  }
};

// Symmetric A with eigenvalues lambda (plain iteration diverges when any |lambda| >= 1).
Linear make_problem(const std::vector<double>& lambda, unsigned seed) {
  const int n = int(lambda.size());
  std::srand(seed);
  const Eigen::MatrixXd m = Eigen::MatrixXd::Random(n, n);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  const Eigen::MatrixXd q = qr.householderQ();
  Eigen::VectorXd l(n);
  for (int i = 0; i < n; ++i) l(i) = lambda[std::size_t(i)];
  return {q * l.asDiagonal() * q.transpose(), Eigen::VectorXd::Random(n)};
}

// Iterates until |r| <= tol |H(x)| (the scheme's relative criterion); returns iterations.
int solve(Acceleration& acc, const Linear& p, Eigen::VectorXd& x, double tol, int max_it) {
  Eigen::VectorXd h(x.size()), next(x.size());
  for (int k = 0; k < max_it; ++k) {
    h = p.A * x + p.b;
    if ((h - x).norm() <= tol * h.norm()) {
      acc.window_done();
      return k + 1;
    }
    acc.compute(k, cs(x), cs(h), ms(next));
    x = next;
  }
  return max_it + 1;
}

AccelerationSettings with(const std::string& method, double relaxation = 0.5) {
  AccelerationSettings s;
  s.method = method;
  s.relaxation = relaxation;
  return s;
}

}  // namespace

TEST(Acceleration, ConstantRelaxationConvergesWhereItShould) {
  // omega (1 - lambda) must lie in (0, 2): lambda = -1.5, omega = 0.5 gives 1.25.
  const Linear p = make_problem({-1.5, 0.3, -0.2}, 1);
  auto acc = make_acceleration(with("constant", 0.5));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  EXPECT_LT(solve(*acc, p, x, 1e-12, 500), 500);
  EXPECT_LT((x - p.fixed_point()).norm(), 1e-10);
}

TEST(Acceleration, AitkenIsExactSecantOnScalarProblem) {
  // H(x) = -3 x + 4, x* = 1: plain iteration diverges; one secant step lands on x*.
  Linear p{Eigen::MatrixXd::Constant(1, 1, -3.0), Eigen::VectorXd::Constant(1, 4.0)};
  auto acc = make_acceleration(with("aitken", 0.1));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  const int it = solve(*acc, p, x, 1e-13, 50);
  EXPECT_LE(it, 3);
  EXPECT_NEAR(x(0), 1.0, 1e-12);
}

// IQN-ILS on a linear problem is a Krylov method: at most n + 1 residuals to converge
// (Degroote 2009), here n = 6 with eigenvalues well outside the unit circle.
TEST(Acceleration, IqnIlsFiniteTerminationOnLinearProblem) {
  const Linear p = make_problem({-4.0, -2.5, 3.0, 0.5, -0.9, 1.7}, 2);
  auto acc = make_acceleration(with("iqn-ils", 0.1));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  const int it = solve(*acc, p, x, 1e-10, 50);
  EXPECT_LE(it, 6 + 2);
  EXPECT_LT((x - p.fixed_point()).norm(), 1e-8);
}

// Reusing the columns of the previous window: the same operator with a new b is solved in
// one quasi-Newton step (plus the evaluation that confirms it) once the Jacobian is known.
TEST(Acceleration, IqnIlsReuseOfPreviousWindows) {
  Linear p = make_problem({-4.0, -2.5, 3.0}, 3);
  AccelerationSettings s = with("iqn-ils", 0.1);
  s.reuse_windows = 2;
  auto reuse = make_acceleration(s);
  s.reuse_windows = 0;
  auto fresh = make_acceleration(s);
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(3), x2 = x1;
  solve(*reuse, p, x1, 1e-12, 50);
  solve(*fresh, p, x2, 1e-12, 50);
  EXPECT_GT(reuse->columns(), 0);
  EXPECT_EQ(fresh->columns(), 0);
  p.b = Eigen::VectorXd::Random(3);
  const int it_reuse = solve(*reuse, p, x1, 1e-10, 50);
  const int it_fresh = solve(*fresh, p, x2, 1e-10, 50);
  EXPECT_LE(it_reuse, 2);
  EXPECT_GT(it_fresh, it_reuse);
  EXPECT_LT((x1 - p.fixed_point()).norm(), 1e-8);
}

// Two consecutive residual differences that are parallel to 1e-13: the older column is
// nearly dependent on the newer one and is filtered out.
TEST(Acceleration, IqnIlsFiltersNearlyDependentColumns) {
  AccelerationSettings s = with("iqn-ils");
  s.filter_limit = 1e-8;
  auto acc = make_acceleration(s);
  const Eigen::Vector3d d(1.0, 2.0, -1.0);
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), next;
  Eigen::Vector3d r(0.5, 0.1, 0.2);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d h = x + r;
    acc->compute(k, cs(x), cs(h), ms(next));
    r += d * (1.0 + 1e-13 * k);
    x += Eigen::Vector3d(0.1 * (k + 1), -0.2, 0.3 * k);
  }
  EXPECT_EQ(acc->columns(), 1);
}

TEST(Acceleration, IqnIlsDropsHistoryWhenSizeChanges) {
  const Linear p = make_problem({-2.0, 0.5}, 4);
  AccelerationSettings s = with("iqn-ils");
  auto acc = make_acceleration(s);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  solve(*acc, p, x, 1e-12, 50);
  ASSERT_GT(acc->columns(), 0);
  const Eigen::VectorXd x3 = Eigen::VectorXd::Zero(3), h3 = Eigen::VectorXd::Ones(3);
  Eigen::VectorXd next(3);
  acc->compute(0, cs(x3), cs(h3), ms(next));
  EXPECT_EQ(acc->columns(), 0);
  // Without history the first step is constant relaxation.
  EXPECT_DOUBLE_EQ(next(0), 0.5);
}

// Save/load restores the state bitwise: the continued iteration is identical.
TEST(Acceleration, SaveLoadBitwise) {
  for (const char* method : {"aitken", "iqn-ils", "constant"}) {
    const Linear p = make_problem({-3.0, 2.0, 0.4, -1.2}, 5);
    auto a = make_acceleration(with(method));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(4), h(4), next(4);
    for (int k = 0; k < 3; ++k) {
      h = p.A * x + p.b;
      a->compute(k, cs(x), cs(h), ms(next));
      x = next;
    }
    auto b = make_acceleration(with(method));
    b->load(a->save());
    h = p.A * x + p.b;
    Eigen::VectorXd na(4), nb(4);
    a->compute(3, cs(x), cs(h), ms(na));
    b->compute(3, cs(x), cs(h), ms(nb));
    for (int i = 0; i < 4; ++i) EXPECT_EQ(na(i), nb(i)) << method;
  }
}

TEST(Acceleration, UnknownMethodIsUserError) {
  try {
    make_acceleration(with("broyden"));
    FAIL() << "no error";
  } catch (const fsi::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("iqn-ils"), std::string::npos);
  }
  EXPECT_THROW(make_acceleration(with("constant", 1.5)), fsi::UserError);
}

// rescale(): history kept in one scaling, rescaled, then used with inputs in the new scaling
// gives the same update as if everything had been in the new scaling from the start (checked
// with a uniform factor 2, for which the least-squares problem is scale invariant: the update
// must simply double).
TEST(Acceleration, IqnIlsRescaleKeepsHistoryConsistent) {
  const Linear p = make_problem({-3.0, 2.0, 0.4}, 6);
  AccelerationSettings s = with("iqn-ils");
  s.reuse_windows = 4;
  auto a = make_acceleration(s);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3), h(3), next(3);
  for (int k = 0; k < 2; ++k) {
    h = p.A * x + p.b;
    a->compute(k, cs(x), cs(h), ms(next));
    x = next;
  }
  a->window_done();
  auto b = make_acceleration(s);
  b->load(a->save());
  const std::vector<double> two(3, 2.0);
  b->rescale(two);
  h = p.A * x + p.b;
  Eigen::VectorXd na(3), nb(3);
  const Eigen::VectorXd x2 = 2.0 * x, h2 = 2.0 * h;
  a->compute(0, cs(x), cs(h), ms(na));
  b->compute(0, cs(x2), cs(h2), ms(nb));
  ASSERT_GT(a->columns(), 0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(nb(i), 2.0 * na(i), 1e-12 * (1 + std::abs(na(i))));
}
