#include "fluid/elliptic_bc.hpp"

namespace fsi::fluid {

std::array<AxisBc, 3> pressure_axis_bcs(const BoundaryConditions& bc) {
  std::array<AxisBc, 3> out{};
  for (int d = 0; d < 3; ++d) {
    if (bc.periodic(d)) continue;  // default: periodic
    auto kind = [&](int side) {
      return bc.at(d, side).kind == BcKind::Outflow ? Bc::Dirichlet : Bc::Neumann;
    };
    out[d] = AxisBc{kind(0), kind(1), Location::Cell};
  }
  return out;
}

std::array<AxisBc, 3> velocity_axis_bcs(const BoundaryConditions& bc, int c) {
  std::array<AxisBc, 3> out{};
  for (int d = 0; d < 3; ++d) {
    if (bc.periodic(d)) {
      out[d] = AxisBc{Bc::Periodic, Bc::Periodic, c == d ? Location::Face : Location::Cell};
      continue;
    }
    auto kind = [&](int side) {
      const BcKind k = bc.at(d, side).kind;
      if (c == d) return k == BcKind::Outflow ? Bc::Neumann : Bc::Dirichlet;
      return (k == BcKind::Wall || k == BcKind::Inflow) ? Bc::Dirichlet : Bc::Neumann;
    };
    out[d] = AxisBc{kind(0), kind(1), c == d ? Location::Face : Location::Cell};
  }
  return out;
}

}  // namespace fsi::fluid
