#pragma once
// The true explicit stable step (issue 8). Velocity Verlet is stable iff h ω_max ≤ 2, where
// ω_max² is the largest eigenvalue of K/ρ, K the linearised bond operator (bond_stiffness.hpp,
// intact bonds, free particles). ω_max² is estimated by power iteration from a deterministic
// high-frequency start (checkerboard × per-id hash), a fixed number of iterations (so the
// result does not depend on a convergence test that round-off could tip differently on
// another decomposition); the Rayleigh quotient approaches ω_max² from below, and the scene's
// dt_safety (< 1) covers what is left. Contact, when on, adds its Gershgorin bound
// 2 kContactSprings k_c V/(δ ρ) to ω_max² (Weyl's inequality: K_bond + K_contact ≤ both bounds
// added), so the step stays safe whether or not contacts are active. Breaking only removes
// positive semi-definite bond terms, so ω_max can only fall when bonds break: the limit of the
// intact body stays safe, and the estimate is refreshed as breaking progresses
// (SolidModel::refresh_stable_dt). The Silling–Askari step (SolidModel::stable_dt)
// bounds the limit from below: it is ≈ 0.47–0.5× the true one for a 3D lattice.
#include <array>
#include <vector>

namespace fsi::solid {

class SolidModel;

// λ ≈ ω_max² (1/s²) of K/ρ after `iterations` power iterations; `mode` (3 arrays, n_local) is the
// start vector when `warm` (else it is initialised) and holds the last iterate (collective).
double bond_operator_lambda_max(SolidModel& m, std::array<std::vector<double>, 3>& mode, int iterations,
                                bool warm);

// 2/ω_max from `iterations` cold power iterations, bonds only (tests).
double linear_stability_dt(SolidModel& m, int iterations);

// The limit rounded down to 20 significant bits: a value that round-off in the reductions
// (which differ with the rank count) cannot change, so every decomposition takes the same step.
double round_down_20_bits(double dt);

}  // namespace fsi::solid
