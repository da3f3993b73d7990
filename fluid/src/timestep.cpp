#include "fluid/timestep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fsi::fluid {

double max_velocity_sum(const Velocity& vel, MPI_Comm comm) {
  const Field& U = vel.u;
  double m = 0.0;
  for (int k = 1; k <= U.nz(); ++k)
    for (int j = 1; j <= U.ny(); ++j) {
      const std::size_t row = U.index(0, j, k);
      const double* u = vel.u.data() + row;
      const double* v = vel.v.data() + row;
      const double* w = vel.w.data() + row;
      for (int i = 1; i <= U.nx(); ++i) {
        const double s = std::abs(u[i]) + std::abs(v[i]) + std::abs(w[i]);
        if (!(s <= m)) m = s;  // keeps NaN
      }
    }
  MPI_Allreduce(MPI_IN_PLACE, &m, 1, MPI_DOUBLE, MPI_MAX, comm);
  return m;
}

double wall_velocity_sum(const BoundaryConditions& bc) {
  double m = 0.0;
  for (const FaceBc& f : bc.face)
    if (f.kind == BcKind::Wall)
      m = std::max(m, std::abs(f.wall_velocity[0]) + std::abs(f.wall_velocity[1]) + std::abs(f.wall_velocity[2]));
  return m;
}

DtLimits dt_limits_for_speed(double velocity_sum, const Grid& grid, double nu,
                             bool explicit_diffusion) {
  const double inf = std::numeric_limits<double>::infinity();
  DtLimits l;
  l.convective = velocity_sum > 0.0 ? std::sqrt(3.0) * grid.spacing / velocity_sum : inf;
  l.viscous = (explicit_diffusion && nu > 0.0) ? 1.65 / 12.0 * grid.spacing * grid.spacing / nu : inf;
  return l;
}

DtLimits dt_limits(const Velocity& vel, const Grid& grid, double nu, bool explicit_diffusion,
                   MPI_Comm comm) {
  return dt_limits_for_speed(max_velocity_sum(vel, comm), grid, nu, explicit_diffusion);
}

}  // namespace fsi::fluid
