#pragma once
// The bond loop: for every owned particle, the PMB force density summed over its bond row
// (partners in global-id order), the tension-only breaking check and the damage bookkeeping
// in one pass. No virtual calls, no branches on the bond state: a broken bond has weight 0,
// a no-fail bond a negative weight (|ω| enters the force).
#include <cstdint>
#include <span>
#include <vector>

namespace fsi::solid {

class SolidModel;

struct BondPass {
  std::int64_t newly_broken = 0;  // directed bonds broken in this pass
  double fracture_energy = 0.0;   // J: Σ over them of (c s0² |ξ| |ω| / 4) V² (energy at s0)
};

// Overwrites m.fx/fy/fz with the bond force densities and m.damage; breaks bonds when
// m.params.breaking. Updates m.broken_bonds, m.fracture_energy_local, m.bonds_changed.
BondPass compute_bond_forces(SolidModel& m);
// The same with breaking on or off regardless of m.params.breaking (quasi-static solves
// equilibrate without breaking, then break in a separate pass).
BondPass compute_bond_forces(SolidModel& m, bool breaking);
// Only the listed owned rows (the other rows' forces and damage are left as they are).
BondPass compute_bond_forces(SolidModel& m, bool breaking, std::span<const std::int32_t> rows);
// Breaking on, but only the breakable bonds stretched beyond max(s_break, s0) break (the
// quasi-static "most stretched first" order); the energy booked per bond is still at s0.
BondPass compute_bond_forces_breaking_above(SolidModel& m, double s_break);
// Largest stretch over the intact breakable bonds (w > 0) at the current positions (ghosts as
// last exchanged), all ranks (collective); −1 when there is none.
double max_breakable_stretch(const SolidModel& m);

}  // namespace fsi::solid
