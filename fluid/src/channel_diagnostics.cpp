#include "fluid/channel_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fluid/flux.hpp"

namespace fsi::fluid {

ChannelMetrics channel_metrics(const FluidState& s, const Grid& g, double mu, const ChannelPlanes& planes,
                               bool periodic_x, MPI_Comm comm) {
  const int nx = g.n_global[0];
  const double h = g.spacing;
  const auto cell_of = [&](double x) { return std::clamp(int(std::floor(x / h)), 0, nx - 1); };
  const int iu = cell_of(planes.x_upstream), id = cell_of(planes.x_downstream);
  const int face = std::clamp(int(std::lround(planes.x_upstream / h)), 1, std::max(1, nx - 1));
  ChannelMetrics m;
  m.x_upstream_used = (iu + 0.5) * h;
  m.x_downstream_used = (id + 0.5) * h;
  // plane_mean(f, 0, I) averages local index I + 1 − offset: cell I of p, face I + 1 of u.
  m.p_upstream = plane_mean(s.p, 0, iu, g, comm);
  m.p_downstream = plane_mean(s.p, 0, id, g, comm);
  if (periodic_x) {  // the driving gradient is not in the periodic p
    m.p_upstream += s.mean_dpdx * m.x_upstream_used;
    m.p_downstream += s.mean_dpdx * m.x_downstream_used;
  }
  m.pressure_drop = m.p_upstream - m.p_downstream;
  m.flow_rate = plane_mean(s.vel.u, 0, face - 1, g, comm) * g.length[1] * g.length[2];
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.permeability = m.pressure_drop != 0.0 && planes.area > 0.0
                       ? m.flow_rate * planes.length * mu / (planes.area * m.pressure_drop)
                       : nan;
  m.permeability_d2 = planes.diameter > 0.0 ? m.permeability / (planes.diameter * planes.diameter) : nan;
  return m;
}

}  // namespace fsi::fluid
