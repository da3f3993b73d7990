#include "fluid/diagnostics.hpp"

#include <array>
#include <cmath>

#include "fluid/flux.hpp"
#include "fluid/operators.hpp"
#include "fluid/timestep.hpp"

namespace fsi::fluid {

double max_velocity_rate(const Velocity& now, const Velocity& before, double dt, MPI_Comm comm) {
  double m = 0.0;
  for (int c = 0; c < 3; ++c) {
    const Field& a = now[c];
    const Field& b = before[c];
    for (int k = 1; k <= a.nz(); ++k)
      for (int j = 1; j <= a.ny(); ++j) {
        const std::size_t row = a.index(0, j, k);
        for (int i = 1; i <= a.nx(); ++i) {
          const double d = std::abs(a.data()[row + i] - b.data()[row + i]);
          if (!(d <= m)) m = d;  // keeps NaN
        }
      }
  }
  MPI_Allreduce(MPI_IN_PLACE, &m, 1, MPI_DOUBLE, MPI_MAX, comm);
  return m / dt;
}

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
