#pragma once
// Global flux constraints: bulk velocity of a periodic channel (constant flow rate) and the
// mass-flux correction of outflow faces (outflow flux := inflow flux, before the projection).
#include <mpi.h>

#include "fluid/bc.hpp"
#include "fluid/field.hpp"
#include "fluid/grid.hpp"

namespace fsi::fluid {

// Volume mean of component d over the interior faces 1..n of every block (collective).
double bulk_velocity(const Field& comp, const Grid& grid, MPI_Comm comm);

// Net volume flux into the domain through all non-periodic faces except outflows, and the
// flux out through the outflow faces, m³/s (collective).
struct BoundaryFluxes {
  double in = 0.0;
  double out = 0.0;
  double outflow_area = 0.0;  // m²
};
BoundaryFluxes boundary_fluxes(const Velocity& vel, const BoundaryConditions& bc, const Grid& grid,
                               MPI_Comm comm);

// Shifts the normal velocity on outflow faces uniformly so that out == in (collective).
// Returns the applied shift, m/s.
double correct_outflow_flux(Velocity& vel, const BoundaryConditions& bc, const Grid& grid,
                            MPI_Comm comm);

// Plane mean of a cell-centred field at global cell-plane index g (0-based) of direction d
// (collective).
double plane_mean(const Field& f, int d, int g, const Grid& grid, MPI_Comm comm);

}  // namespace fsi::fluid
