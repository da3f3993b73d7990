// Reading [fluid.channel] (the kernel is in channel_diagnostics.cpp).
#include "fluid/channel_diagnostics.hpp"

namespace fsi::fluid {

ChannelPlanes read_channel_planes(const fsi::config::Scene& scene, const std::array<double, 3>& length) {
  ChannelPlanes p;
  if (!scene.has("fluid.channel")) return p;
  const auto t = scene.table("fluid.channel");
  p.x_upstream = t.real("x_upstream");
  p.x_downstream = t.real("x_downstream");
  p.length = t.real("medium_length");
  p.area = t.real("cross_section");
  p.diameter = t.real("grain_diameter");
  if (p.area == 0.0) p.area = length[1] * length[2];
  if (!p.enabled()) {
    if (p.x_downstream != 0.0 || p.x_upstream != 0.0)
      t.fail("x_downstream", "must be larger than x_upstream");
    return p;
  }
  if (p.x_downstream > length[0]) t.fail("x_downstream", "lies outside the channel (x > Lx)");
  if (!(p.length > 0.0)) t.fail("medium_length", "needs the medium length L > 0 for the permeability");
  return p;
}

}  // namespace fsi::fluid
