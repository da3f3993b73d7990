#include "fsi/solid/particle_output.hpp"

#include <array>
#include <cstdio>
#include <string>

#include "fsi/h5_writer.hpp"
#include "fsi/solid/diagnostics.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

namespace {
struct StressPart {
  const char* name;
  std::size_t row, col;
};
constexpr std::array<StressPart, 6> kStressParts{
    {{"xx", 0, 0}, {"yy", 1, 1}, {"zz", 2, 2}, {"xy", 0, 1}, {"xz", 0, 2}, {"yz", 1, 2}}};
}  // namespace

ParticleOutput::ParticleOutput(SolidModel& m, std::filesystem::path dir) : m_(m), dir_(std::move(dir)) {
  if (m_.rank == 0) series_ = std::make_unique<XdmfSeries>(dir_ / "particles.xmf", false);
}

void ParticleOutput::write() {
  const auto n = std::size_t(m_.n_own);
  ux_.resize(n);
  uy_.resize(n);
  uz_.resize(n);
  id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ux_[i] = m_.x[i] - m_.X0[i];
    uy_[i] = m_.y[i] - m_.Y0[i];
    uz_[i] = m_.z[i] - m_.Z0[i];
  }
  particle_stress(m_, sigma_, smax_);
  std::vector<std::int64_t> ids(m_.gid.begin(), m_.gid.begin() + std::ptrdiff_t(n));
  removed_.resize(n);  // eroded: removed material (kept in the files at its last place, flagged)
  for (std::size_t i = 0; i < n; ++i) removed_[i] = m_.motion[i] == Motion::Eroded ? 1 : 0;
  char name[64];
  std::snprintf(name, sizeof(name), "particles_%06d.h5", count_++);
  const PointBlock block = make_point_block(m_.comm, n);
  const auto own = [&](const std::vector<double>& v) { return std::span<const double>(v.data(), n); };
  H5SnapshotWriter w(m_.comm, dir_ / name);
  w.set_attribute("time", m_.time);
  w.set_attribute("step", std::int64_t(m_.step));
  w.write_points_vec3("particles/position", block, own(m_.x), own(m_.y), own(m_.z));
  w.write_points_vec3("particles/displacement", block, ux_, uy_, uz_);
  w.write_points_vec3("particles/velocity", block, own(m_.vx), own(m_.vy), own(m_.vz));
  w.write_points("particles/damage", block, own(m_.damage));
  w.write_points("particles/max_principal_stress", block, own(smax_));
  // The symmetric stress tensor's six components (Pa), one dataset each.
  for (std::size_t c = 0; c < kStressParts.size(); ++c) {
    auto& v = stress_[c];
    v.resize(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = sigma_[9 * i + kStressParts[c].row * 3 + kStressParts[c].col];
    w.write_points(std::string("particles/stress_") + kStressParts[c].name, block, std::span<const double>(v));
  }
  w.write_points("particles/id", block, std::span<const std::int64_t>(ids));
  w.write_points("particles/removed", block, std::span<const std::int64_t>(removed_));
  update_markers(m_, markers_);
  const PointBlock mblock = make_point_block(m_.comm, markers_.size());
  w.write_points_vec3("markers/position", mblock, markers_.x, markers_.y, markers_.z);
  w.write_points_vec3("markers/normal", mblock, markers_.nx, markers_.ny, markers_.nz);
  w.write_points("markers/area", mblock, std::span<const double>(markers_.area));
  w.write_points("markers/id", mblock, std::span<const std::int64_t>(markers_.id));
  w.close();
  if (m_.rank == 0) {
    XdmfPointSet ps;
    ps.name = "particles";
    ps.count = block.global;
    ps.positions_dataset = "particles/position";
    ps.attributes = {XdmfAttribute::vector("displacement", "particles/displacement"),
                     XdmfAttribute::vector("velocity", "particles/velocity"),
                     XdmfAttribute::scalar("damage", "particles/damage"),
                     XdmfAttribute::scalar("max_principal_stress", "particles/max_principal_stress"),
                     XdmfAttribute::int_scalar("id", "particles/id"),
                     XdmfAttribute::int_scalar("removed", "particles/removed")};
    for (const auto& part : kStressParts)
      ps.attributes.push_back(XdmfAttribute::scalar(std::string("stress_") + part.name,
                                                    std::string("particles/stress_") + part.name));
    XdmfPointSet ms;
    ms.name = "markers";
    ms.count = mblock.global;
    ms.positions_dataset = "markers/position";
    ms.attributes = {XdmfAttribute::vector("normal", "markers/normal"), XdmfAttribute::scalar("area", "markers/area"),
                     XdmfAttribute::int_scalar("id", "markers/id")};
    series_->add({m_.time, dir_ / name, {ps, ms}});
  }
}

}  // namespace fsi::solid
