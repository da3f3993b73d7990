// Solid bond-kernel benchmark: a cube of n^3 particles (default 41^3, m = 3, ≈ 7e6 directed
// bonds), fracture on, contact off or on, velocity Verlet steps under a small smooth vibration
// (no bond breaks, the breaking check runs on every bond). Prints `name: value unit` lines:
//   solid_bonds_per_s[_no_contact]  directed bond updates per second (force + stretch check +
//                                damage bookkeeping) over all ranks, timed by wall clock (the
//                                headline; with --contact 1, as scenes run); the _cpu figure
//                                alongside is timed by the slowest rank's CPU time (on a shared
//                                machine wall time also measures the other jobs)
//   solid_bytes_per_bond         bond storage (index + offset id + weight + row pointers)
// Usage: bench_solid [--n 41] [--m 3] [--steps 40] [--contact 0|1]
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fsi/solid/bond_kernel.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/solid/model.hpp"
#include "fsi/timer.hpp"

using namespace fsi::solid;

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int n = 41, steps = 40, contact = 0;
  double m = 3.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--n")) n = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--m")) m = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--contact")) contact = std::atoi(argv[i + 1]);
  }
  SolidParams p;
  p.spacing = 1e-3;
  p.horizon_factor = m;
  p.breaking = true;
  p.contact = contact != 0;
  Shape box;
  box.min = {0.0, 0.0, 0.0};
  box.max = {n * p.spacing, n * p.spacing, n * p.spacing};
  p.geometry.ops.push_back({box, false});
  SolidModel model(p, MPI_COMM_WORLD);
  for (std::size_t i = 0; i < std::size_t(model.n_own); ++i) {
    model.vx[i] = 0.01 * std::sin(100.0 * model.X0[i]);
    model.vy[i] = 0.01 * std::cos(70.0 * model.Z0[i]);
  }
  VelocityVerlet verlet(model);
  verlet.advance(model.time + 3 * model.dt);  // warm-up
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = fsi::wall_seconds(), c0 = fsi::process_cpu_seconds();
  for (int s = 0; s < steps; ++s) verlet.step(model.dt);
  const double cpu_local = fsi::process_cpu_seconds() - c0;
  MPI_Barrier(MPI_COMM_WORLD);
  const double wall = fsi::wall_seconds() - t0;
  double cpu = 0.0;  // the slowest rank's CPU time (MPI waits busy-poll, so they count)
  MPI_Allreduce(&cpu_local, &cpu, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  // Kernel only (no exchange, no synchronisation): the sum over ranks of each rank's bond rate
  // by its own CPU time — the parallel efficiency of the compute, free of the waits that a
  // loaded machine adds to the whole-step figure.
  const double k0 = fsi::process_cpu_seconds();
  for (int s = 0; s < steps; ++s) compute_bond_forces(model);
  const double kernel_rate_local = double(model.bonds.size()) * steps / (fsi::process_cpu_seconds() - k0);
  double kernel_rate = 0.0;
  MPI_Allreduce(&kernel_rate_local, &kernel_rate, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  std::int64_t nb = std::int64_t(model.bonds.size()), nbg = 0;
  MPI_Allreduce(&nb, &nbg, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  const std::int64_t broken = model.global_broken_bonds();
  if (std::getenv("SOLID_BENCH_VERBOSE")) {
    const auto& t = verlet.timers();
    std::fprintf(stderr, "rank %d: rows %d bonds %lld kernel %.4g bonds/s cpu %.3f wall %.3f | bonds %.3f exchange %.3f integrate %.3f guard %.3f s\n",
                 model.rank, model.n_own, static_cast<long long>(nb), kernel_rate_local, cpu_local, wall, t.bonds.seconds(),
                 t.exchange.seconds(), t.integrate.seconds(), t.guard.seconds());
  }
  if (model.rank == 0) {
    std::printf("solid_particles: %zu\n", model.lattice.size());
    std::printf("solid_directed_bonds: %lld\n", static_cast<long long>(nbg));
    std::printf("solid_ranks: %d\n", model.nranks);
    std::printf("solid_broken_bonds: %lld\n", static_cast<long long>(broken));
    std::printf("solid_step_wall_time: %.6g s\n", wall / steps);
    std::printf("solid_step_cpu_time: %.6g s\n", cpu / steps);
    const char* name = contact ? "solid_bonds_per_s" : "solid_bonds_per_s_no_contact";
    std::printf("%s: %.4g bonds/s\n", name, double(nbg) * steps / wall);
    std::printf("%s_cpu: %.4g bonds/s\n", name, double(nbg) * steps / cpu);
    std::printf("solid_bytes_per_bond: %.3f B\n", model.bonds.bytes_per_bond());
    std::printf("solid_kernel_bonds_per_s_cpu: %.4g bonds/s\n", kernel_rate);
    const auto& t = verlet.timers();  // rank 0, wall time, whole run incl. warm-up
    std::printf("solid_rank0_wall_breakdown: bonds %.3f exchange %.3f contact %.3f integrate %.3f guard %.3f s\n",
                t.bonds.seconds(), t.exchange.seconds(), t.contact.seconds(), t.integrate.seconds(),
                t.guard.seconds());
  }
  MPI_Finalize();
  return 0;
}
