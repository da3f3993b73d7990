#include "fsi/solid/markers.hpp"

#include <cmath>

#include "fsi/solid/model.hpp"

namespace fsi::solid {

bool update_markers(SolidModel& m, SurfaceMarkers& mk) {
  if (m.bonds_changed) {  // weights edited outside the bond kernel
    ++m.bond_epoch;
    m.bonds_changed = false;
  }
  const bool rebuild = mk.epoch != m.bond_epoch;
  if (rebuild) {
    for (auto* v : {&mk.x, &mk.y, &mk.z, &mk.vx, &mk.vy, &mk.vz, &mk.nx, &mk.ny, &mk.nz, &mk.area}) v->clear();
    mk.particle.clear();
    mk.id.clear();
    const double thickness = m.params.thickness > 0.0 ? m.params.thickness : m.params.spacing;
    const double face_area = m.params.dimension == 3 ? m.params.spacing * m.params.spacing
                                                     : m.params.spacing * thickness;
    const int faces = m.params.dimension == 3 ? 6 : 4;  // 2D: the z faces are the plate's sides
    for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
      if (!m.marker_allowed[i]) continue;
      double s[3] = {0.0, 0.0, 0.0};
      for (int f = 0; f < faces; ++f) {
        const std::int32_t b = m.face_bond[6 * i + std::size_t(f)];
        const bool exposed = b < 0 || m.bonds.w[std::size_t(b)] == 0.0f;
        if (exposed) s[f / 2] += (f % 2 == 0) ? 1.0 : -1.0;
      }
      const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
      if (len == 0.0) continue;
      mk.particle.push_back(std::int32_t(i));
      mk.id.push_back(m.gid[i]);
      mk.nx.push_back(s[0] / len);
      mk.ny.push_back(s[1] / len);
      mk.nz.push_back(s[2] / len);
      mk.area.push_back(len * face_area);
    }
    const std::size_t n = mk.particle.size();
    for (auto* v : {&mk.x, &mk.y, &mk.z, &mk.vx, &mk.vy, &mk.vz}) v->resize(n);
    mk.epoch = m.bond_epoch;
  }
  for (std::size_t k = 0; k < mk.particle.size(); ++k) {
    const auto i = std::size_t(mk.particle[k]);
    mk.x[k] = m.x[i];
    mk.y[k] = m.y[i];
    mk.z[k] = m.z[i];
    mk.vx[k] = m.vx[i];
    mk.vy[k] = m.vy[i];
    mk.vz[k] = m.vz[i];
  }
  return rebuild;
}

}  // namespace fsi::solid
