#include "fsi/rigid/body_load.hpp"

namespace fsi::rigid {

BodyLoad integrate_load(std::span<const Vec3> position, std::span<const double> area,
                        std::span<const double> traction, const Vec3& c) {
  BodyLoad load;
  for (std::size_t k = 0; k < area.size(); ++k) {
    const double f[3] = {traction[3 * k] * area[k], traction[3 * k + 1] * area[k], traction[3 * k + 2] * area[k]};
    const double r[3] = {position[k][0] - c[0], position[k][1] - c[1], position[k][2] - c[2]};
    for (int d = 0; d < 3; ++d) load.force[d] += f[d];
    load.torque[0] += r[1] * f[2] - r[2] * f[1];
    load.torque[1] += r[2] * f[0] - r[0] * f[2];
    load.torque[2] += r[0] * f[1] - r[1] * f[0];
  }
  return load;
}

}  // namespace fsi::rigid
