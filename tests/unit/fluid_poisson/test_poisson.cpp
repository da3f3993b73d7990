// FFT Poisson/Helmholtz solver: (1) the discrete residual of the solved equation, applied with
// an independent operator (reference_operator.hpp), is at round-off for every boundary pair
// and location; (2) manufactured solutions converge at second order. Runs unchanged on one
// rank and on a 2 x 2 decomposition (mpirun -np 4).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <unistd.h>

#include "fluid/decomposition.hpp"
#include "fluid/poisson.hpp"
#include "fsi/error.hpp"
#include "ghosted_block.hpp"
#include "reference_operator.hpp"

using namespace fsi::fluid;
using fsi::fluid::test::GlobalGrid;

namespace {

// Worst figures over all cases, printed by rank 0 at the end of each suite for the record.
struct Worst {
  double residual = 0.0, order_min = 1e9, order_max = 0.0;
  void print_residual(const char* what) const {
    if (rank0()) std::printf("%s: worst relative residual %.3e\n", what, residual);
  }
  void print_order() const {
    if (rank0()) std::printf("observed order %.4f..%.4f\n", order_min, order_max);
  }
  static bool rank0() {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank == 0;
  }
};
Worst& worst() {
  static Worst w;
  return w;
}

const std::array<AxisBc, 5> kCellPairs = {AxisBc{Bc::Periodic, Bc::Periodic, Location::Cell},
                                          AxisBc{Bc::Neumann, Bc::Neumann, Location::Cell},
                                          AxisBc{Bc::Dirichlet, Bc::Dirichlet, Location::Cell},
                                          AxisBc{Bc::Neumann, Bc::Dirichlet, Location::Cell},
                                          AxisBc{Bc::Dirichlet, Bc::Neumann, Location::Cell}};
const std::array<AxisBc, 3> kFacePairs = {AxisBc{Bc::Periodic, Bc::Periodic, Location::Face},
                                          AxisBc{Bc::Dirichlet, Bc::Dirichlet, Location::Face},
                                          AxisBc{Bc::Dirichlet, Bc::Neumann, Location::Face}};

std::string name(const AxisBc& b) {
  auto c = [](Bc x) { return x == Bc::Periodic ? 'P' : (x == Bc::Neumann ? 'N' : 'D'); };
  return std::string{c(b.lower), c(b.upper), b.location == Location::Cell ? 'c' : 'f'};
}
std::string name(const std::array<AxisBc, 3>& bc) {
  return name(bc[0]) + "-" + name(bc[1]) + "-" + name(bc[2]);
}

bool all_singular(const std::array<AxisBc, 3>& bc) {
  for (const auto& b : bc) {
    const bool ok = b.lower == Bc::Periodic || (b.location == Location::Cell &&
                                                b.lower == Bc::Neumann && b.upper == Bc::Neumann);
    if (!ok) return false;
  }
  return true;
}

// Rank layouts to try: automatic, and all ranks on P1 when that differs.
std::vector<std::array<int, 2>> dims_variants() {
  int p = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &p);
  if (p == 1) return {{0, 0}};
  return {{0, 0}, {p, 1}};
}

Decomposition::Options options(const std::array<int, 3>& n, const std::array<AxisBc, 3>& bc,
                               const std::array<int, 2>& dims = {0, 0}) {
  Decomposition::Options o;
  o.cells = n;
  o.dims = dims;
  for (int a = 0; a < 3; ++a) o.periodic[std::size_t(a)] = bc[std::size_t(a)].lower == Bc::Periodic;
  return o;
}

using Equation = std::pair<double, double>;  // (alpha, beta)

// Solves each equation on one decomposition and solver with f given globally; returns the
// global solutions on every rank.
std::vector<std::vector<double>> solve_global(const GlobalGrid& g, const std::vector<double>& f,
                                              const std::vector<Equation>& equations,
                                              double spacing,
                                              const std::array<int, 2>& dims = {0, 0},
                                              MPI_Comm comm = MPI_COMM_WORLD) {
  Decomposition d(comm, options(g.n, g.bc, dims));
  PoissonSolver solver(d, g.bc, spacing, FFTW_ESTIMATE);
  const Extent& e = d.home();
  fsi::fluid::test::Block field(e.n[0], e.n[1], e.n[2]);
  std::vector<std::vector<double>> out;
  for (const auto& [alpha, beta] : equations) {
    field.fill(std::nan(""));  // ghosts must not be read
    for (int k = 0; k < e.n[2]; ++k)
      for (int j = 0; j < e.n[1]; ++j)
        for (int i = 0; i < e.n[0]; ++i)
          field(i + 1, j + 1, k + 1) = f[g.index(e.lo[0] + i, e.lo[1] + j, e.lo[2] + k)];
    solver.solve(field, alpha, beta);
    std::vector<double> local(g.size(), 0.0), phi(g.size(), 0.0);
    for (int k = 0; k < e.n[2]; ++k)
      for (int j = 0; j < e.n[1]; ++j)
        for (int i = 0; i < e.n[0]; ++i)
          local[g.index(e.lo[0] + i, e.lo[1] + j, e.lo[2] + k)] = field(i + 1, j + 1, k + 1);
    MPI_Allreduce(local.data(), phi.data(), int(g.size()), MPI_DOUBLE, MPI_SUM, comm);
    out.push_back(std::move(phi));
  }
  return out;
}

std::vector<double> solve_global(const GlobalGrid& g, const std::vector<double>& f, double alpha,
                                 double beta, double spacing,
                                 const std::array<int, 2>& dims = {0, 0},
                                 MPI_Comm comm = MPI_COMM_WORLD) {
  return solve_global(g, f, {Equation{alpha, beta}}, spacing, dims, comm)[0];
}

// Deterministic pseudo-random right-hand side (same on every rank count).
std::vector<double> random_rhs(const GlobalGrid& g) {
  std::vector<double> f(g.size());
  unsigned long long s = 0x9E3779B97F4A7C15ULL;
  for (auto& v : f) {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    v = double(s % 2000001ULL) / 1000000.0 - 1.0;
  }
  return f;
}

// max |A phi - f| / max |f| over the unknowns, with the compatible part of f for singular cases.
double relative_residual(const GlobalGrid& g, std::vector<double> f, double alpha, double beta,
                         double spacing, const std::vector<double>& phi) {
  if (alpha == 0.0 && all_singular(g.bc)) {
    double mean = 0.0;
    for (double v : f) mean += v;
    mean /= double(f.size());
    for (double& v : f) v -= mean;
  }
  const std::vector<double> af = fsi::fluid::test::apply(g, phi, alpha, beta, spacing);
  double num = 0.0, den = 0.0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::size_t q = g.index(i, j, k);
        if (!g.is_unknown(i, j, k)) {
          if (phi[q] != 0.0) return 1.0;  // boundary faces must come back as zero
          continue;
        }
        num = std::max(num, std::abs(af[q] - f[q]));
        den = std::max(den, std::abs(f[q]));
      }
  return num / den;
}

void check_residuals(const std::array<AxisBc, 3>& bc, const std::array<int, 3>& n = {12, 10, 8}) {
  GlobalGrid g;
  g.n = n;
  g.bc = bc;
  const double dx = 0.1;
  const std::vector<double> f = random_rhs(g);
  // Poisson, and implicit diffusion with a = 0.7 Δ² (a typical nu dt / 2 ratio).
  const Equation poisson{0.0, 1.0}, helmholtz{1.0, -0.7 * dx * dx};
  for (const auto& dims : dims_variants()) {
    const auto phi = solve_global(g, f, {poisson, helmholtz}, dx, dims);
    const double rp = relative_residual(g, f, poisson.first, poisson.second, dx, phi[0]);
    const double rh = relative_residual(g, f, helmholtz.first, helmholtz.second, dx, phi[1]);
    EXPECT_LT(rp, 1e-12) << "Poisson " << name(bc) << " dims " << dims[0] << "x" << dims[1];
    EXPECT_LT(rh, 1e-12) << "Helmholtz " << name(bc) << " dims " << dims[0] << "x" << dims[1];
    worst().residual = std::max({worst().residual, rp, rh});
  }
}

TEST(PoissonResidual, EveryCellCentredPairOnEveryAxis) {
  for (const auto& bx : kCellPairs)
    for (const auto& by : kCellPairs)
      for (const auto& bz : kCellPairs) check_residuals({bx, by, bz});
  worst().print_residual("cell pairs");
}

TEST(PoissonResidual, FaceLocatedUnknownOnEachAxis) {
  for (int a = 0; a < 3; ++a)
    for (const auto& face : kFacePairs)
      for (const auto& other : kCellPairs) {
        std::array<AxisBc, 3> bc{other, kCellPairs[2], kCellPairs[0]};
        bc[std::size_t((a + 1) % 3)] = other;
        bc[std::size_t((a + 2) % 3)] = a == 0 ? kCellPairs[2] : kCellPairs[3];
        bc[std::size_t(a)] = face;
        check_residuals(bc);
      }
  worst().print_residual("cell and face pairs");
}

// Odd cell counts (halfcomplex layout without a Nyquist entry, uneven rank blocks).
TEST(PoissonResidual, OddCellCounts) {
  for (int a = 0; a < 3; ++a) {
    for (const auto& pair : kCellPairs) {
      std::array<AxisBc, 3> bc{kCellPairs[0], kCellPairs[3], kCellPairs[0]};
      bc[std::size_t(a)] = pair;
      check_residuals(bc, {9, 7, 5});
    }
    for (const auto& face : kFacePairs) {
      std::array<AxisBc, 3> bc{kCellPairs[1], kCellPairs[2], kCellPairs[0]};
      bc[std::size_t(a)] = face;
      check_residuals(bc, {9, 7, 5});
    }
  }
  worst().print_residual("odd counts");
}

// 2D runs: a single cell along z (periodic or Neumann), every pair in x and y.
TEST(PoissonResidual, SingleCellAxis) {
  for (const auto& bx : kCellPairs)
    for (const auto& by : kCellPairs) {
      check_residuals({bx, by, kCellPairs[0]}, {12, 10, 1});
      check_residuals({bx, by, kCellPairs[1]}, {12, 10, 1});
    }
  check_residuals({kFacePairs[2], kCellPairs[2], kCellPairs[0]}, {12, 10, 1});
  check_residuals({kCellPairs[3], kFacePairs[1], kCellPairs[0]}, {12, 10, 1});
  worst().print_residual("single-cell z");
}

// Manufactured eigenfunction per axis (satisfies the pair's continuous BC on [0, 1]).
struct Mode {
  double k;  // wavenumber, 1/m
  double (*f)(double, double);
};
Mode mode_for(const AxisBc& b) {
  using std::numbers::pi;
  if (b.lower == Bc::Periodic)
    return {2 * pi, [](double k, double x) { return std::cos(k * x) + std::sin(k * x); }};
  if (b.lower == Bc::Neumann && b.upper == Bc::Neumann)
    return {pi, [](double k, double x) { return std::cos(k * x); }};
  if (b.lower == Bc::Dirichlet && b.upper == Bc::Dirichlet)
    return {pi, [](double k, double x) { return std::sin(k * x); }};
  if (b.lower == Bc::Neumann) return {pi / 2, [](double k, double x) { return std::cos(k * x); }};
  return {pi / 2, [](double k, double x) { return std::sin(k * x); }};
}

// Max error of the discrete solutions against the analytic one v on an n^3 grid of [0, 1]^3,
// per equation: (alpha + beta ∇²) v = (alpha - beta k²) v, solved with f = v and scaled.
std::vector<double> manufactured_errors(const std::array<AxisBc, 3>& bc, int n,
                                        const std::vector<Equation>& equations) {
  GlobalGrid g;
  g.n = {n, n, n};
  g.bc = bc;
  const double dx = 1.0 / n;
  std::array<Mode, 3> m{mode_for(bc[0]), mode_for(bc[1]), mode_for(bc[2])};
  const double k2 = m[0].k * m[0].k + m[1].k * m[1].k + m[2].k * m[2].k;
  std::vector<double> exact(g.size());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::array<int, 3> idx{i, j, k};
        double v = 1.0;
        for (int a = 0; a < 3; ++a) {
          const double x =
              (idx[std::size_t(a)] + (bc[std::size_t(a)].location == Location::Cell ? 0.5 : 1.0)) *
              dx;
          v *= m[std::size_t(a)].f(m[std::size_t(a)].k, x);
        }
        exact[g.index(i, j, k)] = v;
      }
  const auto phi = solve_global(g, exact, equations, dx);
  std::vector<double> errors;
  for (std::size_t e = 0; e < equations.size(); ++e) {
    const double c = equations[e].first - equations[e].second * k2;
    double err = 0.0;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          if (g.is_unknown(i, j, k)) {
            const std::size_t q = g.index(i, j, k);
            err = std::max(err, std::abs(c * phi[e][q] - exact[q]));
          }
    errors.push_back(err);
  }
  return errors;
}

void check_order(const std::array<AxisBc, 3>& bc) {
  const std::vector<Equation> equations{{0.0, 1.0}, {1.0, -0.05}};
  const auto e16 = manufactured_errors(bc, 16, equations);
  const auto e32 = manufactured_errors(bc, 32, equations);
  for (std::size_t e = 0; e < equations.size(); ++e) {
    const double order = std::log2(e16[e] / e32[e]);
    worst().order_min = std::min(worst().order_min, order);
    worst().order_max = std::max(worst().order_max, order);
    const double alpha = equations[e].first;
    EXPECT_GT(order, 1.9) << name(bc) << " alpha " << alpha << ": e16 " << e16[e] << " e32 "
                          << e32[e];
    EXPECT_LT(order, 2.1) << name(bc) << " alpha " << alpha;
    EXPECT_LT(e32[e], 0.05) << name(bc);
  }
}

TEST(PoissonConvergence, SecondOrderForEachPairOnEachAxis) {
  for (int a = 0; a < 3; ++a)
    for (const auto& pair : kCellPairs) {
      std::array<AxisBc, 3> bc{kCellPairs[0], kCellPairs[1], kCellPairs[0]};  // P, NN, P
      bc[std::size_t(a)] = pair;
      check_order(bc);
    }
  for (int a = 0; a < 3; ++a)
    for (const auto& face : kFacePairs) {
      std::array<AxisBc, 3> bc{kCellPairs[2], kCellPairs[2], kCellPairs[0]};  // DD, DD, P
      bc[std::size_t(a)] = face;
      check_order(bc);
    }
  worst().print_order();
}

// The distributed solution equals a one-rank solve of the same problem (every rank solves it
// alone on MPI_COMM_SELF) to round-off: the property the fluid's decomposition-invariance check
// (1e-12 across 1, 2, 4 ranks) builds on.
TEST(PoissonInvariance, SameSolutionOnOneRankAndOnTheDecomposition) {
  const std::array<std::array<AxisBc, 3>, 3> cases = {
      std::array<AxisBc, 3>{kCellPairs[0], kCellPairs[1], kCellPairs[0]},   // channel p
      std::array<AxisBc, 3>{kCellPairs[3], kCellPairs[1], kCellPairs[0]},   // in/outflow p
      std::array<AxisBc, 3>{kFacePairs[2], kCellPairs[2], kCellPairs[0]}};  // u, in/outflow
  for (const auto& bc : cases)
    for (const auto& dims : dims_variants()) {
      GlobalGrid g;
      g.n = {16, 12, 10};
      g.bc = bc;
      const std::vector<double> f = random_rhs(g);
      for (const auto& [alpha, beta] : {std::pair{0.0, 1.0}, std::pair{1.0, -0.02}}) {
        const auto dist = solve_global(g, f, alpha, beta, 0.1, dims);
        const auto serial = solve_global(g, f, alpha, beta, 0.1, {0, 0}, MPI_COMM_SELF);
        double diff = 0.0, scale = 0.0;
        for (std::size_t q = 0; q < g.size(); ++q) {
          diff = std::max(diff, std::abs(dist[q] - serial[q]));
          scale = std::max(scale, std::abs(serial[q]));
        }
        EXPECT_LT(diff / scale, 1e-13) << name(bc) << " alpha " << alpha;
      }
    }
}

// Mistakes a scene can make come back as UserError with a message, not as a crash.
TEST(PoissonErrors, UnsupportedOrInconsistentSetupsAreUserErrors) {
  const AxisBc per{}, nn{Bc::Neumann, Bc::Neumann, Location::Cell};
  EXPECT_THROW(axis_spectrum(8, AxisBc{Bc::Periodic, Bc::Neumann, Location::Cell}), fsi::UserError);
  EXPECT_THROW(axis_spectrum(8, AxisBc{Bc::Neumann, Bc::Neumann, Location::Face}), fsi::UserError);
  Decomposition::Options o;
  o.cells = {8, 8, 8};
  o.periodic = {true, false, true};
  Decomposition d(MPI_COMM_WORLD, o);
  EXPECT_THROW(PoissonSolver(d, {nn, nn, per}, 0.1, FFTW_ESTIMATE), fsi::UserError);
  o.dims = {3, 5};
  EXPECT_THROW(Decomposition(MPI_COMM_WORLD, o), fsi::UserError);
}

}  // namespace

namespace {

// With the wisdom a run saved, a new planner finds every plan without measuring
// (FFTW_WISDOM_ONLY would fail otherwise) and the solves are bitwise identical.
TEST(PoissonWisdom, SavedWisdomReproducesThePlans) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // Per process (ctest may run the 1-, 2- and 4-rank tests at the same time).
  const std::string path = ::testing::TempDir() + "fluid_poisson_wisdom_" +
                           std::to_string(getpid()) + "_" + std::to_string(rank);
  Decomposition::Options o;
  o.cells = {24, 12, 16};
  o.periodic = {true, false, true};
  Decomposition d(MPI_COMM_WORLD, o);
  const std::array<AxisBc, 3> bc{kCellPairs[0], kCellPairs[1], kCellPairs[0]};
  std::vector<double> f(d.home().size());
  for (std::size_t q = 0; q < f.size(); ++q) f[q] = std::sin(0.37 * double(q));
  std::vector<double> a = f, b = f;
  {
    PoissonSolver measured(d, bc, 0.1, FFTW_MEASURE);
    measured.solve(a, 0.0, 1.0);
    save_fftw_wisdom(path);
  }
  fftw_forget_wisdom();
  EXPECT_THROW(PoissonSolver(d, bc, 0.1, FFTW_MEASURE | FFTW_WISDOM_ONLY), fsi::UserError);
  ASSERT_TRUE(load_fftw_wisdom(path));
  PoissonSolver replayed(d, bc, 0.1, FFTW_MEASURE | FFTW_WISDOM_ONLY);
  replayed.solve(b, 0.0, 1.0);
  EXPECT_EQ(a, b);
  EXPECT_FALSE(load_fftw_wisdom(path + ".absent"));
  std::remove(path.c_str());
}

}  // namespace
