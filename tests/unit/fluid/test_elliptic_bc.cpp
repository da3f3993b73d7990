// The Helmholtz/Poisson solves behind the stepper agree with the ghost rules the stepper applies
// (BoundaryUpdater): solve (1 − a∇²)x = f with the axis BCs of elliptic_bc, rebuild ghosts with
// velocity_increment()/pressure(), apply the 7-point operator, and compare with f.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <random>

#include "fluid/bc.hpp"
#include "fluid/decomposition.hpp"
#include "fluid/driver.hpp"
#include "fluid/elliptic_bc.hpp"
#include "fluid/halo.hpp"
#include "fluid/operators.hpp"
#include "fluid/poisson.hpp"

using namespace fsi::fluid;

namespace {

BoundaryConditions make_bc(std::array<BcKind, 6> k) {
  BoundaryConditions bc;
  for (int i = 0; i < 6; ++i) bc.face[i].kind = k[i];
  return bc;
}

// Max |(1 − a L)x − f| over the unknowns of component c (c = 3: pressure, Poisson when a < 0).
double residual(const BoundaryConditions& bc, int c, double a) {
  Decomposition::Options o;
  o.cells = {12, 10, 8};
  for (int d = 0; d < 3; ++d) o.periodic[d] = bc.periodic(d);
  Decomposition dec(MPI_COMM_WORLD, o);
  const Grid g = make_grid(dec, {1.2, 1.0, 0.8});
  Halo halo(dec);
  BoundaryUpdater bu(bc, g);
  const auto axis = c == 3 ? pressure_axis_bcs(bc) : velocity_axis_bcs(bc, c);
  PoissonSolver solver(dec, axis, g.spacing, FFTW_ESTIMATE);
  const auto& n = g.n_local;
  Velocity vel(n[0], n[1], n[2]);
  Field& x = c == 3 ? vel.u : vel[c];
  Field f(n[0], n[1], n[2]);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (int k = 1; k <= n[2]; ++k)
    for (int j = 1; j <= n[1]; ++j)
      for (int i = 1; i <= n[0]; ++i) f(i, j, k) = uni(rng);
  if (c == 3) {  // singular Poisson: zero-mean right-hand side
    double s = 0;
    for (int k = 1; k <= n[2]; ++k)
      for (int j = 1; j <= n[1]; ++j)
        for (int i = 1; i <= n[0]; ++i) s += f(i, j, k);
    s /= double(g.cells_global());
    bool singular = true;
    for (const auto& ab : axis) singular = singular && ab.lower != Bc::Dirichlet && ab.upper != Bc::Dirichlet;
    if (singular)
      for (int k = 1; k <= n[2]; ++k)
        for (int j = 1; j <= n[1]; ++j)
          for (int i = 1; i <= n[0]; ++i) f(i, j, k) -= s;
  }
  x = f;
  if (c == 3) solver.solve_poisson(x); else solver.solve_helmholtz(x, a);
  halo.exchange(x);
  if (c == 3) bu.pressure(x); else bu.velocity_increment(vel);
  Field lap(n[0], n[1], n[2]);
  laplacian(x, g, lap);
  double worst = 0;
  for (int k = 1; k <= n[2]; ++k)
    for (int j = 1; j <= n[1]; ++j)
      for (int i = 1; i <= n[0]; ++i) {
        if (c < 3) {  // skip boundary faces that are not unknowns (wall / inflow faces)
          const int idx[3] = {i, j, k};
          const BcKind hi = bc.at(c, 1).kind;
          if (!bc.periodic(c) && idx[c] == n[c] && g.at_hi[c] && hi != BcKind::Outflow) continue;
        }
        const double lhs = c == 3 ? lap(i, j, k) : x(i, j, k) - a * lap(i, j, k);
        worst = std::max(worst, std::abs(lhs - f(i, j, k)));
      }
  return worst;
}

}  // namespace

TEST(EllipticBc, HelmholtzAndPoissonMatchGhostRules) {
  using K = BcKind;
  const std::vector<std::array<BcKind, 6>> combos = {
      {K::Periodic, K::Periodic, K::Periodic, K::Periodic, K::Periodic, K::Periodic},
      {K::Periodic, K::Periodic, K::Wall, K::Wall, K::Periodic, K::Periodic},
      {K::Periodic, K::Periodic, K::Wall, K::FreeSlip, K::Periodic, K::Periodic},
      {K::Inflow, K::Outflow, K::Wall, K::Wall, K::Periodic, K::Periodic},
      {K::Inflow, K::Outflow, K::FreeSlip, K::FreeSlip, K::Wall, K::Wall},
      {K::Wall, K::Wall, K::Wall, K::Wall, K::Wall, K::Wall},
  };
  for (std::size_t q = 0; q < combos.size(); ++q) {
    const auto bc = make_bc(combos[q]);
    for (int c = 0; c < 4; ++c) {
      const double r = residual(bc, c, 0.003);
      EXPECT_LT(r, 1e-10) << "combination " << q << ", component " << c;
    }
  }
}
