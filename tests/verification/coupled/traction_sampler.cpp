// The fluid's traction sampler (fluid/include/fluid/coupled_traction.hpp) against manufactured
// fields for which its staggered differences and trilinear interpolation are exact:
//   u_c = Σ_d B_cd x_d + Σ_d Q_cd x_d² + Σ_{d<e} C_cde x_d x_e + R_c x y z,  p = p0 + g·x + h x y,
// set on every local index including ghosts, on a pencil decomposition of the ranks given
// (mpirun -np 4: 2 × 2). At random points over the whole domain (many within half a cell of a
// block side, where the sampler extrapolates) with random normals, the sampled traction equals
// (−p I + μ(∇u + ∇uᵀ)) n, p including the mean driving gradient, to round-off (checked: 1e-12
// relative to the largest traction), and every point is evaluated by exactly one rank, also with
// periodic axes where points outside [0, L) wrap around.
//   coupled_traction_sampler OUT_DIR  -> OUT_DIR/metrics.json
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "fluid/coupled_traction.hpp"
#include "fluid/decomposition.hpp"
#include "fluid/driver.hpp"
#include "fsi/output.hpp"

namespace {
using fsi::fluid::Grid;
using V3 = std::array<double, 3>;

struct Manufactured {
  double B[3][3] = {{0.3, -1.1, 0.4}, {0.7, 0.2, -0.5}, {-0.6, 0.9, 0.1}};
  double Q[3][3] = {{0.5, -0.8, 0.3}, {-0.4, 0.6, 0.2}, {0.1, -0.3, 0.7}};
  double C[3][3] = {
      {0.2, -0.7, 0.5}, {0.4, 0.3, -0.9}, {-0.2, 0.8, 0.6}};  // pairs (0,1) (0,2) (1,2)
  double R[3] = {0.9, -0.4, 0.3};
  double p0 = 0.25, g[3] = {-0.6, 0.35, 0.8}, h = 0.45;

  double u(int c, const V3& x) const {
    double v = R[c] * x[0] * x[1] * x[2] + C[c][0] * x[0] * x[1] + C[c][1] * x[0] * x[2] +
               C[c][2] * x[1] * x[2];
    for (int d = 0; d < 3; ++d) v += B[c][d] * x[d] + Q[c][d] * x[d] * x[d];
    return v;
  }
  double grad(int c, int d, const V3& x) const {
    double v = B[c][d] + 2.0 * Q[c][d] * x[d];
    if (d == 0) v += C[c][0] * x[1] + C[c][1] * x[2] + R[c] * x[1] * x[2];
    if (d == 1) v += C[c][0] * x[0] + C[c][2] * x[2] + R[c] * x[0] * x[2];
    if (d == 2) v += C[c][1] * x[0] + C[c][2] * x[1] + R[c] * x[0] * x[1];
    return v;
  }
  double p(const V3& x) const {
    return p0 + g[0] * x[0] + g[1] * x[1] + g[2] * x[2] + h * x[0] * x[1];
  }
};

// Returns true when every check passed (on all ranks).
bool run(const std::filesystem::path& out) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const double wall0 = MPI_Wtime();

  fsi::fluid::Decomposition::Options o;
  o.cells = {12, 10, 8};
  o.periodic = {false, false, false};
  fsi::fluid::Decomposition decomp(MPI_COMM_WORLD, o);
  const Grid grid = fsi::fluid::make_grid(decomp, {1.2, 1.0, 0.8});
  fsi::fluid::FluidState s(grid.n_local[0], grid.n_local[1], grid.n_local[2]);
  const Manufactured f;
  const auto& n = grid.n_local;
  for (int k = 0; k <= n[2] + 1; ++k)
    for (int j = 0; j <= n[1] + 1; ++j)
      for (int i = 0; i <= n[0] + 1; ++i) {
        const int idx[3] = {i, j, k};
        const V3 xc{grid.centre(0, i), grid.centre(1, j), grid.centre(2, k)};
        s.p(i, j, k) = f.p(xc);
        for (int c = 0; c < 3; ++c) {
          V3 x = xc;
          x[c] = grid.face(c, idx[c]);
          s.vel[c](i, j, k) = f.u(c, x);
        }
      }

  fsi::fluid::FluidSettings settings;
  settings.nu = 0.013;
  settings.rho = 1.7;
  settings.forcing = fsi::fluid::Forcing::PressureGradient;
  settings.pressure_gradient = 0.55;  // p_phys = p − G x
  settings.flow_dir = 0;
  const double mu = settings.rho * settings.nu;
  const fsi::fluid::TractionSampler sampler(grid, settings, {false, false, false});

  std::mt19937_64 rng(12345);  // the same points on every rank
  std::uniform_real_distribution<double> uni(0.0, 1.0), sym(-1.0, 1.0);
  const int npoints = 4000;
  double err = 0.0, tmax = 0.0;
  long long owned = 0;
  for (int q = 0; q < npoints; ++q) {
    V3 x{uni(rng) * 1.2, uni(rng) * 1.0, uni(rng) * 0.8};
    if (q % 2 == 0) {  // snap one coordinate to within 0.02 Δ of a cell face (block sides included)
      const int d = q % 3;
      x[d] = std::clamp(std::round(x[d] / grid.spacing) * grid.spacing + 0.002 * sym(rng), 0.0,
                        grid.length[d] * (1.0 - 1e-12));
    }
    V3 nv{sym(rng), sym(rng), sym(rng)};
    const double len = std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    for (double& c : nv) c /= len;
    if (!sampler.owns(x)) continue;
    ++owned;
    const V3 t = sampler.traction(s, x, nv);
    const double p = f.p(x) - settings.pressure_gradient * x[0];
    for (int c = 0; c < 3; ++c) {
      double ref = -p * nv[c];
      for (int d = 0; d < 3; ++d) ref += mu * (f.grad(c, d, x) + f.grad(d, c, x)) * nv[d];
      err = std::max(err, std::abs(t[c] - ref));
      tmax = std::max(tmax, std::abs(ref));
    }
  }
  // Ownership with periodic x and z: points shifted by whole periods and points beyond the y
  // walls still belong to exactly one rank.
  const fsi::fluid::TractionSampler periodic(grid, settings, {true, false, true});
  long long owned_periodic = 0;
  for (int q = 0; q < npoints; ++q) {
    const V3 x{uni(rng) * 3.6 - 1.2, uni(rng) * 1.2 - 0.1, uni(rng) * 2.4 - 0.8};
    if (periodic.owns(x)) ++owned_periodic;
  }
  double g_err = 0.0, g_tmax = 0.0;
  long long g_owned = 0, g_owned_periodic = 0;
  MPI_Allreduce(&err, &g_err, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&tmax, &g_tmax, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&owned, &g_owned, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(&owned_periodic, &g_owned_periodic, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  bool passed = true;
  if (rank == 0) {
    fsi::Metrics m("coupled_traction_sampler");
    using K = fsi::Check::Kind;
    m.add({"traction_error_rel", g_err / g_tmax, 1e-12, 0.0, K::AtMost});
    m.add({"points_owned_once", double(g_owned), double(npoints), 0.0, K::AbsDiff});
    m.add(
        {"points_owned_once_periodic", double(g_owned_periodic), double(npoints), 0.0, K::AbsDiff});
    m.value("ranks", size);
    m.value("traction_max", g_tmax);
    m.write(out / "metrics.json", MPI_Wtime() - wall0);
    for (const auto& c : m.checks())
      std::printf("%s: %s value %.6g reference %.6g\n", c.passed() ? "passed" : "FAILED",
                  c.name.c_str(), c.value, c.reference);
    passed = m.passed();
  }
  int ok = passed ? 1 : 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return ok == 1;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const bool ok = run(argc > 1 ? argv[1] : ".");  // the decomposition is freed before MPI_Finalize
  MPI_Finalize();
  return ok ? 0 : 1;
}
