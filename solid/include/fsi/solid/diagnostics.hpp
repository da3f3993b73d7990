#pragma once
// Diagnostics of the solid state (collective over the model's communicator where noted).
#include <array>
#include <cstdint>
#include <vector>

namespace fsi::solid {

class SolidModel;

struct Energies {
  double kinetic = 0.0;   // J: Σ ρ v² V / 2
  double elastic = 0.0;   // J: Σ_i V Σ_j (1/2) w_ij V, w = |ω| c s² |ξ| / 2 (intact bonds)
  double fracture = 0.0;  // J: energy at s0 of the broken bonds (bond_kernel.hpp)
  double total() const { return kinetic + elastic + fracture; }
};
Energies energies(const SolidModel& m);  // collective

struct StretchStats {
  double min = 0.0, max = 0.0, mean = 0.0, rms = 0.0;
  std::int64_t intact = 0, broken = 0;  // directed bonds
};
StretchStats stretch_stats(const SolidModel& m);  // collective

// Stress per owned particle (DESIGN.md §4): σ_i = ½ Σ_j f_ij ⊗ ζ_ij V_j (Pa), symmetrised,
// 9 entries per particle (row-major), and its largest principal value.
void particle_stress(const SolidModel& m, std::vector<double>& sigma, std::vector<double>& max_principal);

}  // namespace fsi::solid
