#include "fsi/solid/medium_diagnostics.hpp"

#include <mpi.h>

#include "fsi/error.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

MediumBox medium_box(const config::Scene& scene, const Geometry& geometry) {
  MediumBox box;
  const auto t = scene.table("solid");
  const auto lo = t.reals("medium_min"), hi = t.reals("medium_max");
  if (!lo.empty() || !hi.empty()) {
    if (lo.size() != 3) t.fail("medium_min", "needs three coordinates [x, y, z] (with medium_max)");
    if (hi.size() != 3) t.fail("medium_max", "needs three coordinates [x, y, z] (with medium_min)");
    for (int d = 0; d < 3; ++d) {
      box.min[d] = lo[d];
      box.max[d] = hi[d];
    }
    if (!box.valid()) t.fail("medium_max", "must exceed medium_min in every direction");
    return box;
  }
  for (const auto& op : geometry.ops)
    if (op.shape.kind == Shape::Kind::Porous && !op.subtract) return {op.shape.min, op.shape.max};
  return box;
}

MediumMetrics medium_metrics(const SolidModel& m, const MediumBox& box, const std::vector<std::uint8_t>* alive) {
  std::int64_t counts[2] = {0, 0};  // in the box now, medium particles (reference in the box)
  double damage = 0.0;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    if (alive && !(*alive)[i]) continue;
    if (box.contains(m.x[i], m.y[i], m.z[i])) ++counts[0];
    if (box.contains(m.X0[i], m.Y0[i], m.Z0[i])) {
      ++counts[1];
      damage += m.damage[i];
    }
  }
  std::int64_t g[2];
  double gd = 0.0;
  MPI_Allreduce(counts, g, 2, MPI_INT64_T, MPI_SUM, m.comm);
  MPI_Allreduce(&damage, &gd, 1, MPI_DOUBLE, MPI_SUM, m.comm);
  MediumMetrics r;
  r.particles_in_box = g[0];
  r.porosity = 1.0 - double(g[0]) * m.volume / box.volume();
  r.mean_damage = g[1] > 0 ? gd / double(g[1]) : 0.0;
  r.broken_bonds = m.global_broken_bonds();
  return r;
}

}  // namespace fsi::solid
