#include "fluid/diagnostics.hpp"

#include <array>
#include <cmath>

#include "fluid/flux.hpp"
#include "fluid/operators.hpp"
#include "fluid/timestep.hpp"

namespace fsi::fluid {

StepDiagnostics diagnose(const FluidState& s, const Grid& grid, const BoundaryConditions& bc,
                         const FluidSettings& settings, MPI_Comm comm) {
  StepDiagnostics d;
  double ke = 0.0;
  const Field& U = s.vel.u;
  for (int k = 1; k <= U.nz(); ++k)
    for (int j = 1; j <= U.ny(); ++j) {
      const std::size_t row = U.index(0, j, k);
      const double* u = s.vel.u.data() + row;
      const double* v = s.vel.v.data() + row;
      const double* w = s.vel.w.data() + row;
      for (int i = 1; i <= U.nx(); ++i) ke += u[i] * u[i] + v[i] * v[i] + w[i] * w[i];
    }
  double div = max_abs_divergence_local(s.vel, grid);
  MPI_Allreduce(MPI_IN_PLACE, &ke, 1, MPI_DOUBLE, MPI_SUM, comm);
  MPI_Allreduce(MPI_IN_PLACE, &div, 1, MPI_DOUBLE, MPI_MAX, comm);
  d.kinetic_energy = 0.5 * ke / double(grid.cells_global());
  d.max_divergence = div;
  const int f = settings.flow_dir;
  const int f1 = (f + 1) % 3, f2 = (f + 2) % 3;
  d.flow_rate = bulk_velocity(s.vel[f], grid, comm) * grid.length[f1] * grid.length[f2];
  if (bc.periodic(f)) {
    d.pressure_drop = -s.mean_dpdx * grid.length[f];
  } else {
    d.pressure_drop = plane_mean(s.p, f, 0, grid, comm) -
                      plane_mean(s.p, f, grid.n_global[f] - 1, grid, comm);
  }
  d.max_velocity_sum = max_velocity_sum(s.vel, comm);
  return d;
}

}  // namespace fsi::fluid
