// bench_fluid CASE [STEPS]: time per cell per RK3 step (three substeps, all Poisson and
// Helmholtz solves included) of the fluid solver on the seed's 128 × 64 × 64 grid at Re_b = 10
// (h = 0.1 m, U_b = 0.1 m/s, ν = 1e-3 m²/s), printed as `name: value unit`.
// CASE: channel | inout | channel_implicit | inout_implicit | tgv64. Run under mpirun -np N; the
// suffix of the printed name is "" on 1 rank and "_<N>ranks" otherwise.
// Also prints the step a run would take (dt, s) and the wall time per simulated second.
#include <fftw3.h>
#include <mpi.h>

#include <cstdio>
#include <numbers>
#include <string>

#include "fluid/driver.hpp"
#include "fluid/run_config.hpp"
#include "fsi/timer.hpp"

using namespace fsi::fluid;

namespace {

RunConfig channel_config(bool inout, bool implicit) {
  RunConfig c;
  c.cells = {128, 64, 64};
  c.length = {0.2, 0.1, 0.1};
  c.settings.nu = 1e-3;
  c.settings.rho = 1000.0;
  c.settings.bulk_velocity = 0.1;
  c.settings.diffusion = implicit ? Diffusion::Implicit : Diffusion::Explicit;
  c.settings.forcing = inout ? Forcing::None : Forcing::FlowRate;
  c.init.kind = InitKind::Poiseuille;
  const BcKind x_lo = inout ? BcKind::Inflow : BcKind::Periodic;
  const BcKind x_hi = inout ? BcKind::Outflow : BcKind::Periodic;
  const BcKind kinds[6] = {x_lo, x_hi, BcKind::Wall, BcKind::Wall, BcKind::Periodic, BcKind::Periodic};
  for (int i = 0; i < 6; ++i) {
    c.bc.face[i].kind = kinds[i];
    c.bc.face[i].bulk_velocity = 0.1;
  }
  c.velocity_scale = 0.1;
  return c;
}

RunConfig tgv_config() {
  RunConfig c;
  const double L = 2 * std::numbers::pi;
  c.cells = {64, 64, 64};
  c.length = {L, L, L};
  c.settings.nu = 0.01;
  c.settings.rho = 1.0;
  c.init.kind = InitKind::TaylorGreen;
  c.init.velocity = 1.0;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string which = argc > 1 ? argv[1] : "channel";
  const int steps = argc > 2 ? std::stoi(argv[2]) : 10;
  RunConfig c = which == "tgv64" ? tgv_config()
                                 : channel_config(which.find("inout") != std::string::npos,
                                                  which.find("implicit") != std::string::npos);
  c.cfl = 0.9;
  c.steps = 1 << 30;
  c.fftw_flags = FFTW_MEASURE;
  {
  FluidDriver d(c, MPI_COMM_WORLD, {});
  d.prepare();
  const double dt = d.next_dt();
  d.advance(dt);  // warm-up (first touch, FFTW wisdom in cache)
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = fsi::wall_seconds();
  const double c0 = fsi::process_cpu_seconds();
  for (int s = 0; s < steps; ++s) d.advance(d.next_dt());
  const double cpu = fsi::process_cpu_seconds() - c0;
  MPI_Barrier(MPI_COMM_WORLD);
  const double wall = fsi::wall_seconds() - t0;
  if (rank == 0) {
    const double ns = 1e9 * wall / (double(d.grid().cells_global()) * steps);
    char suffix[32] = "";
    if (size > 1) std::snprintf(suffix, sizeof suffix, "_%dranks", size);
    const char* name = which.c_str();
    std::printf("fluid_%s_ns_per_cell_step%s: %.1f ns\n", name, suffix, ns);
    // CPU time of rank 0: on a shared machine, the wall time without the time slices others took.
    std::printf("fluid_%s_cpu_ns_per_cell_step%s: %.1f ns\n", name, suffix,
                1e9 * cpu / (double(d.grid().cells_global()) * steps));
    std::printf("fluid_%s_dt%s: %.4g s\n", name, suffix, dt);
    std::printf("fluid_%s_wall_per_sim_second%s: %.4g s\n", name, suffix, wall / steps / dt);
    // Stage breakdown over all steps (warm-up included), per cell-step.
    const auto& t = d.stepper().timers();
    const double per = 1e9 / (double(d.grid().cells_global()) * (steps + 1));
    std::printf("fluid_%s_momentum_ns%s: %.1f ns\n", name, suffix, t.momentum.seconds() * per);
    std::printf("fluid_%s_helmholtz_ns%s: %.1f ns\n", name, suffix, t.helmholtz.seconds() * per);
    std::printf("fluid_%s_poisson_ns%s: %.1f ns\n", name, suffix, t.poisson.seconds() * per);
    std::printf("fluid_%s_halo_bc_ns%s: %.1f ns\n", name, suffix, t.boundary.seconds() * per);
  }
  }
  MPI_Finalize();
  return 0;
}
