#pragma once
// G0 calibration (DESIGN.md §4): from the bond-stretch distribution of the unbroken deformed
// equilibrium, the critical stretch s0 at a chosen exceedance probability p (0.1 % / 0.3 % of the
// intact bonds stretch more than s0), then G0 = 6Eδ s0²/5 in 3D (2D: 9Eδ s0²/(4π) plane stress,
// 12Eδ s0²/(5π) plane strain; the inverses of PmbMaterial::make).
#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

namespace fsi::solid {

class SolidModel;
struct SolidParams;

// The exact order statistic of a sample distributed over `comm`: with N values in all and
// k = ⌊p N⌋, the (N − k)-th smallest value (1-based), so at most k values exceed it (exactly k
// without ties). Collective; a bisection on the ordered bit patterns of the doubles (≤ 64
// reductions of a count), no gathering. Throws UserError for an empty sample or p outside [0, 1).
double exceedance_quantile(std::span<const double> local, double p, MPI_Comm comm);

// Stretches of this rank's intact breakable bonds (w > 0: no-fail and broken bonds left out).
// Each pair appears in both partners' rows with the same stretch, so quantiles are unchanged.
void intact_stretches(const SolidModel& m, std::vector<double>& out);

// G0 (J/m²) that gives the critical stretch s0 for the model's E, δ and dimension.
double fracture_energy_for_stretch(const SolidParams& params, double horizon, double s0);

struct Calibration {
  double exceedance = 0.0;
  double s0 = 0.0;
  double fracture_energy = 0.0;  // J/m²
  std::int64_t bonds = 0;        // intact directed bonds sampled
};

// Collective: computes s0 from the current state, sets m.material.s0 and returns it with G0.
Calibration calibrate_critical_stretch(SolidModel& m, double exceedance);

}  // namespace fsi::solid
