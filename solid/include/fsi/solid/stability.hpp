#pragma once
// Sharp stability limit of velocity Verlet for the linearised bond operator: Verlet is stable
// iff h ω_max ≤ 2, ω_max² = the largest eigenvalue of K/ρ with
//   (K u)_i = −Σ_j c |ω| V (n·(u_j − u_i)) n / |ξ|  (n = ξ/|ξ|, intact bonds, free particles).
// Estimated by power iteration. The Silling–Askari step (SolidModel::stable_dt) bounds it from
// below: for a 3D lattice it is ≈ √3 times smaller (it drops the n⊗n direction factor).
namespace fsi::solid {

class SolidModel;

// 2/ω_max from `iterations` power iterations (collective; exchanges ghosts of the iterate).
double linear_stability_dt(SolidModel& m, int iterations);

}  // namespace fsi::solid
