#pragma once
// Channel results of the porous-channel scene (DESIGN.md §4 "Scene diagnostics"): the flow rate
// Q through the channel, the plane-averaged pressure at two x-planes just upstream and just
// downstream of the medium, Δp = p_up − p_down and the Darcy permeability
//   k = Q L μ / (S Δp)   (m²),  also k/D²,
// L the medium's length along x, S its cross-section, μ = ρν. Collective over the fluid's
// communicator; correct on any pencil decomposition (every cell of a plane is summed exactly
// once, by the rank that owns it: fluid/flux.hpp plane_mean).
//
// Where the values sit on the staggered grid: each plane snaps to the cell-centre plane of the
// cell containing it (p lives at cell centres), x_used = (I + ½)Δ with I = ⌊x/Δ⌋ clamped to
// 0..nx−1; Q is the flux Σ u Δ² through the u-face plane nearest the upstream plane (face
// I_f = round(x_up/Δ) clamped to 1..nx−1, an interior face). The pressure average is over the
// whole channel cross-section (all cells of the plane), so the planes must lie outside the
// medium (a plane through solid would average the IBM's interior pressure).
#include <mpi.h>

#include "fluid/grid.hpp"
#include "fluid/state.hpp"

namespace fsi::fluid {

struct ChannelPlanes {
  double x_upstream = 0.0;    // m
  double x_downstream = 0.0;  // m, > x_upstream
  double length = 0.0;        // m, medium length L along x
  double area = 0.0;          // m², cross-section S
  double diameter = 0.0;      // m, grain diameter D for k/D² (0: k/D² not reported)
  bool enabled() const { return x_downstream > x_upstream; }
};

struct ChannelMetrics {
  double flow_rate = 0.0;        // m³/s
  double p_upstream = 0.0;       // Pa, plane average
  double p_downstream = 0.0;     // Pa
  double pressure_drop = 0.0;    // Pa, p_upstream − p_downstream
  double permeability = 0.0;     // m², NaN when Δp = 0
  double permeability_d2 = 0.0;  // k/D², NaN when D = 0 or Δp = 0
  double x_upstream_used = 0.0;  // m, the cell-centre planes actually averaged
  double x_downstream_used = 0.0;
};

// μ = dynamic viscosity (Pa s). With x periodic (a forced periodic channel) the plane pressures
// include the driving gradient, p + (dp/dx)_mean x (FluidState::mean_dpdx).
ChannelMetrics channel_metrics(const FluidState& s, const Grid& g, double mu, const ChannelPlanes& planes,
                               bool periodic_x, MPI_Comm comm);

}  // namespace fsi::fluid

#include "fsi/config.hpp"

namespace fsi::fluid {

// [fluid.channel] of a scene validated with fluid_schema(); `length` = the domain size (for the
// default S = Ly Lz). Throws UserError (naming the key) for planes outside the domain or a
// medium length <= 0 when the diagnostics are on.
ChannelPlanes read_channel_planes(const fsi::config::Scene& scene, const std::array<double, 3>& length);

}  // namespace fsi::fluid
