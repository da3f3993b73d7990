#pragma once
// Particle snapshots: one parallel HDF5 file per output time (particles_NNNNNN.h5: position,
// displacement, velocity, damage, largest principal stress, id; and the surface markers:
// position, normal, area, particle id) and an XDMF temporal collection (particles.xmf) with a
// "particles" and a "markers" point set per time for ParaView.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "fsi/solid/markers.hpp"
#include "fsi/xdmf.hpp"

namespace fsi::solid {

class SolidModel;

class ParticleOutput {
 public:
  ParticleOutput(SolidModel& m, std::filesystem::path dir);
  void write();  // collective

 private:
  SolidModel& m_;
  std::filesystem::path dir_;
  int count_ = 0;
  std::unique_ptr<XdmfSeries> series_;
  std::vector<double> ux_, uy_, uz_, sigma_, smax_, id_;
  std::array<std::vector<double>, 6> stress_;  // σ_xx, σ_yy, σ_zz, σ_xy, σ_xz, σ_yz (Pa)
  std::vector<std::int64_t> removed_;  // 1 = eroded (solid.particles_removed)
  SurfaceMarkers markers_;
};

}  // namespace fsi::solid
