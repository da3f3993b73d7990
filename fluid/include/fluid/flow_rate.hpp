#pragma once
// Constant flow rate in a channel periodic along the flow direction (CaNS `is_forced`): after
// each substep's predictor, a uniform body force f/(γΔt) restores the bulk velocity U_b. With
// explicit diffusion the force just shifts u by f. With Crank–Nicolson the force must act inside
// the implicit solve, or the steady state drifts by O(Δt) near walls: the response to a unit
// force is g = (1 − a∇²)⁻¹ 1 (a 1D tridiagonal across the single wall-bounded direction, solved
// here on every rank), and u += f g with f = (U_b − ⟨u⟩)/⟨g⟩.
#include <mpi.h>

#include <vector>

#include "fluid/bc.hpp"
#include "fluid/field.hpp"
#include "fluid/grid.hpp"

namespace fsi::fluid {

class FlowRateForcing {
 public:
  FlowRateForcing(const Grid& grid, const BoundaryConditions& bc, int flow_dir, double bulk_velocity);
  // a = γΔtν/2 of the substep's implicit solve (0 with explicit diffusion). Returns f (m/s), the
  // velocity the force f/(γΔt) adds to the bulk. `unit_response` (may be null): a field holding
  // (1 − a∇²)⁻¹ 1 when the cross-section has two wall-bounded directions (a duct).
  double apply(Field& u, double a, MPI_Comm comm, const Field* unit_response);
  // True when apply() with a > 0 needs unit_response (duct).
  bool needs_unit_response() const { return wall_dirs_ == 2; }

 private:
  Grid grid_;
  int flow_dir_;
  double bulk_;
  int wall_dir_ = -1;  // the single wall-bounded cross direction, -1 if none
  int wall_dirs_ = 0;
  std::array<double, 2> ghost_sign_{};  // ghost = sign × first interior at lo / hi
  std::vector<double> g_, c_, d_;       // profile and Thomas scratch (size n of wall_dir)
};

}  // namespace fsi::fluid
