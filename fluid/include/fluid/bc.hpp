#pragma once
// Boundary conditions per face of the box and their ghost-cell updates (CaNS `bound`).
// Faces are numbered 2d + side (side 0 = low, 1 = high): x_lo, x_hi, y_lo, y_hi, z_lo, z_hi.
// Conventions on the staggered grid (see field.hpp): the velocity component normal to a face
// has its boundary value ON the face (index 0 or n); tangential components and p have a
// ghost half a cell outside. Inflow is a low face, outflow a high face (flow in +d).
#include <array>
#include <string>

#include "fluid/field.hpp"
#include "fluid/grid.hpp"

namespace fsi::fluid {

enum class BcKind { Periodic, Wall, FreeSlip, Inflow, Outflow };
enum class InflowProfile { Uniform, Poiseuille };
enum class OutflowKind { ZeroGradient, Convective };

struct FaceBc {
  BcKind kind = BcKind::Periodic;
  std::array<double, 3> wall_velocity{};  // m/s, tangential components of a moving wall
  InflowProfile profile = InflowProfile::Poiseuille;
  double bulk_velocity = 0.0;  // m/s, inflow bulk velocity
  OutflowKind outflow = OutflowKind::ZeroGradient;
};

struct BoundaryConditions {
  std::array<FaceBc, 6> face{};
  // Shift the outflow faces' normal velocity after the predictor so that the outflux equals the
  // influx before the projection. With p = 0 on the outflow face the projection alone conserves
  // mass to round-off; the shift also frees the outlet pressure level, so the steady state then
  // depends on Δt and on explicit vs implicit diffusion (measured: 0.5% in the pressure drop).
  bool outflow_flux_correction = false;
  const FaceBc& at(int d, int side) const { return face[2 * d + side]; }
  bool periodic(int d) const { return face[2 * d].kind == BcKind::Periodic; }
  bool has_outflow() const;
  bool has_inflow() const;
  // Throws UserError when the combination is not supported (message says why and what to do).
  void check() const;
};

BcKind parse_bc_kind(const std::string& name);
std::string to_string(BcKind kind);

// Inflow profile value at a point of the face (transverse coordinates t1, t2 of the two
// directions other than the normal one, m). Poiseuille: parabolic in each wall-bounded
// transverse direction, normalised so the bulk over the face is the given bulk velocity.
class InflowShape {
 public:
  InflowShape() = default;
  InflowShape(const BoundaryConditions& bc, const Grid& grid, int normal_dir);
  double operator()(double t1, double t2) const;
  double bulk() const { return bulk_; }

 private:
  int d1_ = 1, d2_ = 2;
  bool par1_ = false, par2_ = false;  // parabolic in d1 / d2
  std::array<double, 3> length_{};
  double bulk_ = 0.0;
  double scale_ = 1.0;  // discrete normalisation: mean over the face's cell centres = bulk
};

// Ghost and boundary values of the velocity after the interior was updated (halos already
// exchanged): walls, free-slip, inflow (the shape of the low face of each direction with an
// inflow), outflow zero-gradient. A convective outflow's boundary face is advanced by the
// substep (apply_convective_outflow), not here.
class BoundaryUpdater {
 public:
  BoundaryUpdater(const BoundaryConditions& bc, const Grid& grid);
  void velocity(Velocity& vel) const;
  // Homogeneous version for velocity increments (implicit diffusion): the same ghost rules with
  // all prescribed values zero.
  void velocity_increment(Velocity& vel) const;
  // Pressure / φ ghosts: Neumann at walls, free-slip and inflow; Dirichlet (0) at outflow.
  void pressure(Field& p) const;
  const BoundaryConditions& conditions() const { return bc_; }

 private:
  void velocity_impl(Velocity& vel, bool homogeneous) const;
  BoundaryConditions bc_;
  Grid grid_;
  std::array<InflowShape, 3> inflow_{};
};

}  // namespace fsi::fluid
