#include "fluid/flux.hpp"

#include <array>

namespace fsi::fluid {
namespace {

// Sum of f over the face plane at local index a normal to d (interior of the other two).
double plane_sum(const Field& f, int d, int a) {
  const int n[3] = {f.nx(), f.ny(), f.nz()};
  const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
  int idx[3];
  idx[d] = a;
  double s = 0.0;
  for (int q = 1; q <= n[d2]; ++q)
    for (int p = 1; p <= n[d1]; ++p) {
      idx[d1] = p;
      idx[d2] = q;
      s += f(idx[0], idx[1], idx[2]);
    }
  return s;
}

}  // namespace

double bulk_velocity(const Field& comp, const Grid& grid, MPI_Comm comm) {
  double s = 0.0;
  for (int k = 1; k <= comp.nz(); ++k)
    for (int j = 1; j <= comp.ny(); ++j) {
      const std::size_t row = comp.index(0, j, k);
      const double* a = comp.data() + row;
      for (int i = 1; i <= comp.nx(); ++i) s += a[i];
    }
  MPI_Allreduce(MPI_IN_PLACE, &s, 1, MPI_DOUBLE, MPI_SUM, comm);
  return s / double(grid.cells_global());
}

BoundaryFluxes boundary_fluxes(const Velocity& vel, const BoundaryConditions& bc, const Grid& grid,
                               MPI_Comm comm) {
  const double area = grid.spacing * grid.spacing;
  std::array<double, 3> sums{};  // in, out, outflow area
  for (int d = 0; d < 3; ++d) {
    if (bc.periodic(d)) continue;
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      if (side == 0 ? !grid.at_lo[d] : !grid.at_hi[d]) continue;
      const double s = plane_sum(vel[d], d, side == 0 ? 0 : grid.n_local[d]) * area;
      if (bc.at(d, side).kind == BcKind::Outflow) {
        sums[1] += s;
      } else {
        sums[0] += side == 0 ? s : -s;
      }
    }
    if (bc.at(d, 1).kind == BcKind::Outflow && grid.at_hi[d])
      sums[2] += double(grid.n_local[d1]) * grid.n_local[d2] * area;
  }
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), 3, MPI_DOUBLE, MPI_SUM, comm);
  return {sums[0], sums[1], sums[2]};
}

double correct_outflow_flux(Velocity& vel, const BoundaryConditions& bc, const Grid& grid,
                            MPI_Comm comm) {
  const BoundaryFluxes f = boundary_fluxes(vel, bc, grid, comm);
  if (f.outflow_area <= 0.0) return 0.0;
  const double shift = (f.in - f.out) / f.outflow_area;
  for (int d = 0; d < 3; ++d) {
    if (bc.at(d, 1).kind != BcKind::Outflow || !grid.at_hi[d]) continue;
    Field& c = vel[d];
    const int n[3] = {c.nx(), c.ny(), c.nz()};
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    int idx[3];
    idx[d] = grid.n_local[d];
    for (int q = 1; q <= n[d2]; ++q)
      for (int p = 1; p <= n[d1]; ++p) {
        idx[d1] = p;
        idx[d2] = q;
        c(idx[0], idx[1], idx[2]) += shift;
      }
  }
  return shift;
}

double plane_mean(const Field& f, int d, int g, const Grid& grid, MPI_Comm comm) {
  double s = 0.0;
  const int local = g - grid.offset[d] + 1;
  if (local >= 1 && local <= grid.n_local[d]) s = plane_sum(f, d, local);
  MPI_Allreduce(MPI_IN_PLACE, &s, 1, MPI_DOUBLE, MPI_SUM, comm);
  const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
  return s / (double(grid.n_global[d1]) * grid.n_global[d2]);
}

}  // namespace fsi::fluid
