#pragma once
// Contact: short-range repulsion (as LAMMPS PERI's PMB short-range force) between any two
// particles not joined by an intact bond — fragments, crack faces, and family members whose
// bond broke — and against rigid planar walls.
//   pair: d_ij = min(0.9 |ξ0_ij|, 1.35 Δ_s) (|ξ0| = reference distance); when r < d_ij,
//         f_i += k V_j (d_ij − r)/δ · (x_i − x_j)/r,  k = contact_stiffness · c0 (default 15).
//   wall: g = (x − p)·n; when g < Δ_s/2, f_i += k V (Δ_s/2 − g)/δ · n.
// One contact spring stiffens a particle by k V/δ (force density per m); the stable step adds
// kContactSprings of them to the Silling–Askari sum. Candidate pairs (r < 1.35 Δ_s + skin)
// come from a cell list rebuilt when any particle moved more than skin/2 since the last build.
// On several ranks each rebuild also refreshes the contact ghosts: the owned positions are
// all-gathered, and every off-rank particle within the candidate distance of an owned one that
// is not already a bond ghost becomes a contact ghost (exchanged every step like bond ghosts),
// so fragments meet across rank boundaries exactly as on one rank.
#include <cstdint>
#include <vector>

namespace fsi::solid {

class SolidModel;

inline constexpr double kContactSprings = 6.0;  // assumed simultaneous contacts per particle

struct ContactList {
  std::vector<std::int64_t> row;    // n_own + 1
  std::vector<std::int32_t> nbr;    // local index
  std::vector<std::int64_t> bond;   // bond id of the pair in the owner's row, or -1
  std::vector<double> distance;     // d_ij (m)
  std::vector<double> xb, yb, zb;   // owned positions at the last build
  std::vector<std::int32_t> cell_head, cell_next;  // scratch for the cell list
  std::vector<double> gx, gy, gz;                  // all-gathered positions (several ranks)
  std::int64_t builds = 0;
  std::int64_t active = 0;  // pair contacts that pushed (cumulative over force evaluations)
};

// Contact stiffness factor k (N/m^6), see above.
double contact_stiffness(const SolidModel& m);
void build_contact_list(SolidModel& m);
// Several ranks: refresh the contact ghosts and their exchange (collective; see above).
void update_contact_ghosts(SolidModel& m, double cut);
// True on every rank when some particle moved more than skin/2 (collective).
bool contact_needs_rebuild(const SolidModel& m);
// Adds contact force densities to m.fx/fy/fz (pairs and walls).
void add_contact_forces(SolidModel& m);

}  // namespace fsi::solid
