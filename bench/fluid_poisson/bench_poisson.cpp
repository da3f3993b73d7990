// Time per FFT Poisson solve on a channel grid (walls in y): prints
//   fluid_poisson_ms_per_solve<suffix>: <median> ms, fluid_poisson_ns_per_cell<suffix> (median)
//   and fluid_poisson_min_ms_per_solve<suffix> (fastest solve).
// Usage: fluid_poisson_bench [nx ny nz] [solves] [suffix] [bc]   bc = channel | inout | helmholtz_v
// (channel: x, z periodic; inout: x Neumann-Dirichlet as with inflow/outflow, z periodic;
// helmholtz_v: (1 - a L) v = f for the wall-normal velocity, face Dirichlet pair in y).
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fluid/decomposition.hpp"
#include "fluid/poisson.hpp"

using namespace fsi::fluid;

namespace {

void run(int argc, char** argv) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  Int3 cells{128, 64, 64};
  if (argc >= 4) cells = {std::atoi(argv[1]), std::atoi(argv[2]), std::atoi(argv[3])};
  const int solves = argc >= 5 ? std::atoi(argv[4]) : 20;
  const std::string suffix = argc >= 6 ? argv[5] : "";
  const std::string kind = argc >= 7 ? argv[6] : "channel";
  const AxisBc periodic{Bc::Periodic, Bc::Periodic, Location::Cell};
  const AxisBc walls{Bc::Neumann, Bc::Neumann, Location::Cell};
  const AxisBc inout{Bc::Neumann, Bc::Dirichlet, Location::Cell};
  const AxisBc wall_normal{Bc::Dirichlet, Bc::Dirichlet, Location::Face};
  const bool helmholtz = kind == "helmholtz_v";
  const std::array<AxisBc, 3> bc{kind == "inout" ? inout : periodic,
                                 helmholtz ? wall_normal : walls, periodic};
  const double spacing = 1.0 / cells[1];
  // Helmholtz: a = nu gamma dt / 2 with the seed's nu = 1e-3 m²/s and dt 25x the viscous limit.
  const double alpha = helmholtz ? 1.0 : 0.0;
  const double beta = helmholtz ? -0.5 * 25.0 * (1.65 / 12.0) * spacing * spacing : 1.0;
  Decomposition::Options o;
  o.cells = cells;
  o.periodic = {kind != "inout", false, true};
  Decomposition dec(MPI_COMM_WORLD, o);
  const double t_plan0 = MPI_Wtime();
  PoissonSolver solver(dec, bc, spacing, FFTW_MEASURE);
  const double t_plan = MPI_Wtime() - t_plan0;
  std::vector<double> f(dec.home().size());
  std::vector<double> work(f.size());
  for (std::size_t q = 0; q < f.size(); ++q) f[q] = double((q * 7919) % 1000) / 1000.0 - 0.5;
  std::vector<double> times;
  for (int s = 0; s < solves + 3; ++s) {
    std::copy(f.begin(), f.end(), work.begin());
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime();
    solver.solve(work, alpha, beta);
    MPI_Barrier(MPI_COMM_WORLD);
    if (s >= 3) times.push_back(MPI_Wtime() - t0);  // the first solves warm caches and MPI
  }
  std::sort(times.begin(), times.end());
  const double median = times[times.size() / 2];
  const double cells_total = double(cells[0]) * cells[1] * cells[2];
  if (rank == 0) {
    std::printf("# %s %dx%dx%d on %d ranks (%d x %d), %d solves, plan %.2f s, min %.3f ms\n",
                kind.c_str(), cells[0], cells[1], cells[2], dec.size(), dec.dims()[0],
                dec.dims()[1], solves, t_plan, times.front() * 1e3);
    const char* name = helmholtz ? "fluid_helmholtz" : "fluid_poisson";
    std::printf("%s_ms_per_solve%s: %.3f ms\n", name, suffix.c_str(), median * 1e3);
    std::printf("%s_ns_per_cell%s: %.2f ns\n", name, suffix.c_str(), median * 1e9 / cells_total);
    // The fastest solve: the least disturbed by other processes on a shared machine.
    std::printf("%s_min_ms_per_solve%s: %.3f ms\n", name, suffix.c_str(), times.front() * 1e3);
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  run(argc, argv);  // solver and decomposition free their MPI objects before MPI_Finalize
  MPI_Finalize();
  return 0;
}
