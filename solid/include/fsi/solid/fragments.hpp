#pragma once
// Fragments in the quasi-static mode: particles no longer connected through intact bonds to an
// anchor (a clamped or prescribed particle) have no static equilibrium. They are found by label
// propagation over intact bonds (Gauss–Seidel sweeps along the particle order on each rank,
// ghost exchange of the labels between sweeps, until no label changes on any rank) and eroded:
// Motion::Eroded (held in place, zero velocity), never markers, counted with their volume.
#include <cstdint>
#include <vector>

namespace fsi::solid {

class SolidModel;

struct Erosion {
  std::int64_t particles = 0;  // eroded now, all ranks
  double volume = 0.0;         // m^3
};

// label: scratch of n_local entries (kept by the caller to avoid allocation). Collective.
Erosion erode_fragments(SolidModel& m, std::vector<double>& label);

}  // namespace fsi::solid
