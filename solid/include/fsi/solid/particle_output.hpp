#pragma once
// Particle snapshots: one parallel HDF5 file per output time (particles_NNNNNN.h5: position,
// displacement, velocity, damage, largest principal stress, id) and an XDMF temporal collection
// (particles.xmf) for ParaView.
#include <filesystem>
#include <memory>
#include <vector>

#include "fsi/xdmf.hpp"

namespace fsi::solid {

class SolidModel;

class ParticleOutput {
 public:
  ParticleOutput(const SolidModel& m, std::filesystem::path dir);
  void write();  // collective

 private:
  const SolidModel& m_;
  std::filesystem::path dir_;
  int count_ = 0;
  std::unique_ptr<XdmfSeries> series_;
  std::vector<double> ux_, uy_, uz_, sigma_, smax_, id_;
};

}  // namespace fsi::solid
