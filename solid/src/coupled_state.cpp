#include "fsi/solid/coupled_state.hpp"

#include "fsi/solid/model.hpp"

namespace fsi::solid {

void SolidSnapshot::save(const SolidModel& m) {
  x_ = m.x;  // vector copy-assignment reuses the capacity when the size is unchanged
  y_ = m.y;
  z_ = m.z;
  vx_ = m.vx;
  vy_ = m.vy;
  vz_ = m.vz;
  damage_ = m.damage;
  w_ = m.bonds.w;
  time_ = m.time;
  step_ = m.step;
  broken_ = m.broken_bonds;
  fracture_energy_ = m.fracture_energy_local;
  valid_ = true;
}

void SolidSnapshot::restore(SolidModel& m) const {
  if (!valid_) return;
  m.x = x_;
  m.y = y_;
  m.z = z_;
  m.vx = vx_;
  m.vy = vy_;
  m.vz = vz_;
  m.damage = damage_;
  const bool weights_changed = m.bonds.w != w_;
  m.bonds.w = w_;
  m.time = time_;
  m.step = step_;
  m.broken_bonds = broken_;
  m.fracture_energy_local = fracture_energy_;
  if (weights_changed) m.bonds_changed = true;
}

}  // namespace fsi::solid
