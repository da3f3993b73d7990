// Decomposition invariance (issue 3): the same scene on 1 rank and on 1×2, 2×1, 2×2 pencils
// (run under mpirun -np 4, sub-communicators per layout) gives the same u, v, w, p to 1e-12
// (relative to the field's max). Different layouts change only the order of floating-point sums
// in the transposes and transforms, so round-off is the only admissible difference.
#include <fftw3.h>

#include <cmath>
#include <iostream>

#include "fsi/timer.hpp"
#include "harness.hpp"

namespace fsi::fluid::verify {
namespace {

// The four fields on the whole grid (interior values), replicated on every rank of d's comm.
std::vector<double> gather_global(const FluidDriver& d) {
  const Grid& g = d.grid();
  const std::size_t n = std::size_t(g.cells_global());
  std::vector<double> all(4 * n, 0.0);
  for (int q = 0; q < 4; ++q) {
    const Field& f = q < 3 ? d.state().vel[q] : d.state().p;
    for (int k = 1; k <= g.n_local[2]; ++k)
      for (int j = 1; j <= g.n_local[1]; ++j)
        for (int i = 1; i <= g.n_local[0]; ++i) {
          const std::size_t gi = std::size_t(g.offset[0] + i - 1) +
                                 std::size_t(g.n_global[0]) * (std::size_t(g.offset[1] + j - 1) +
                                                               std::size_t(g.n_global[1]) * std::size_t(g.offset[2] + k - 1));
          all[q * n + gi] = f(i, j, k);
        }
  }
  MPI_Allreduce(MPI_IN_PLACE, all.data(), int(all.size()), MPI_DOUBLE, MPI_SUM, d.comm());
  return all;
}

}  // namespace

int decomposition(const Context& ctx) {
  const double t0 = wall_seconds();
  Metrics m("fluid_decomposition_invariance");
  int world = 1;
  MPI_Comm_size(ctx.comm, &world);
  if (world < 4) {
    if (ctx.rank == 0) std::cerr << "decomposition: run with mpirun -np 4" << std::endl;
    return 1;
  }
  struct Scene {
    std::string name;
    std::vector<std::string> overrides;
  };
  const std::vector<Scene> scenes = {
      {"channel_flow_rate_implicit",
       {"fluid.bc.y_lo=\"wall\"", "fluid.bc.y_hi=\"wall\"", "fluid.forcing=\"flow-rate\"",
        "fluid.diffusion=\"implicit\"", "fluid.steps=10"}},
      {"inflow_outflow_explicit",
       {"fluid.bc.x_lo=\"inflow\"", "fluid.bc.x_hi=\"outflow\"", "fluid.bc.y_lo=\"wall\"",
        "fluid.bc.y_hi=\"wall\"", "fluid.steps=10"}},
      {"triperiodic", {"fluid.steps=10"}},
  };
  struct Layout {
    std::string name;
    int ranks;
    std::array<int, 2> dims;
  };
  const std::vector<Layout> layouts = {{"1x2", 2, {1, 2}}, {"2x1", 2, {2, 1}}, {"2x2", 4, {2, 2}}};
  for (const auto& s : scenes) {
    auto cfg = load_config(ctx, "fluid_bc_combos.toml", s.overrides);
    cfg.fftw_flags = FFTW_ESTIMATE;  // deterministic plans
    std::vector<double> reference;
    {
      MPI_Comm one;
      MPI_Comm_split(ctx.comm, ctx.rank == 0 ? 0 : MPI_UNDEFINED, 0, &one);
      if (ctx.rank == 0) {
        auto c1 = cfg;
        c1.decomposition = {1, 1};
        Context sub = ctx;
        sub.comm = one;
        auto d = run_scene(sub, c1);
        reference = gather_global(*d);
        MPI_Comm_free(&one);
      }
      int size = int(reference.size());
      MPI_Bcast(&size, 1, MPI_INT, 0, ctx.comm);
      reference.resize(std::size_t(size));
      MPI_Bcast(reference.data(), size, MPI_DOUBLE, 0, ctx.comm);
    }
    double scale = 0.0;
    for (double v : reference) scale = std::max(scale, std::abs(v));
    for (const auto& l : layouts) {
      MPI_Comm sub_comm;
      MPI_Comm_split(ctx.comm, ctx.rank < l.ranks ? 0 : MPI_UNDEFINED, ctx.rank, &sub_comm);
      double diff = 0.0;
      if (ctx.rank < l.ranks) {
        auto c = cfg;
        c.decomposition = l.dims;
        Context sub = ctx;
        sub.comm = sub_comm;
        auto d = run_scene(sub, c);
        const auto got = gather_global(*d);
        for (std::size_t i = 0; i < got.size(); ++i) diff = std::max(diff, std::abs(got[i] - reference[i]));
        MPI_Comm_free(&sub_comm);
      }
      MPI_Allreduce(MPI_IN_PLACE, &diff, 1, MPI_DOUBLE, MPI_MAX, ctx.comm);
      m.add({s.name + "_" + l.name + "_vs_1rank_max_rel_diff", diff / scale, 0.0, 1e-12,
             Check::Kind::AbsDiff});
    }
  }
  return finish(ctx, m, wall_seconds() - t0);
}

}  // namespace fsi::fluid::verify
