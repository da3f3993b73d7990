#pragma once
// The delta support of one forcing point for one velocity component, laid out for the forcing
// loops of ImmersedBoundary (ibm.hpp), which interpolate and spread every marker 2–3 times per
// RK3 substep: delta_stencil()'s weights with the local indices premultiplied by the field
// strides, so a point is ox + oy + oz. Points this rank does not own carry weight 0 and offset 0
// (a ghost point, read or incremented by exactly 0), so the 27-point loops have no branches and
// no index arithmetic; the sums are DeltaStencil's term for term, in the same order
// (tests/unit/fluid_ibm/test_stencil.cpp). 108 bytes per point and component (DeltaStencil: 112).
#include <array>
#include <cstddef>
#include <cstdint>

#include "fluid/field.hpp"
#include "fluid/grid.hpp"
#include "fluid/ibm_delta.hpp"

namespace fsi::fluid {

struct FlatStencil {
  std::array<std::array<double, 3>, 3> weight{};        // [direction][point] φ(r), 0 where not owned
  std::array<std::array<std::int32_t, 3>, 3> offset{};  // [direction][point] index × stride, 0 where not owned

  // Σ f φφφ over the points this rank owns (the partial interpolation Σ f δ Δ³).
  double interpolate(const Field& f) const {
    double s = 0.0;
    const double* a = f.data();
    visit([&](std::int32_t p, double w) { s += a[p] * w; });
    return s;
  }
  // f += value φφφ at the points this rank owns.
  void spread(Field& f, double value) const {
    double* a = f.data();
    visit([&](std::int32_t p, double w) { a[p] += value * w; });
  }

 private:
  // visit(point offset, φφφ) over the 27 points, z outermost (DeltaStencil's order).
  template <class Visit>
  void visit(Visit&& op) const {
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t j = 0; j < 3; ++j) {
        const double wjk = weight[2][k] * weight[1][j];
        const std::int32_t base = offset[2][k] + offset[1][j];
        for (std::size_t i = 0; i < 3; ++i) op(base + offset[0][i], weight[0][i] * wjk);
      }
  }
};

// `st` (a stencil on this rank's block) for Fields of the block's shape (grid.n_local plus one
// ghost layer per side). Throws std::length_error if the block has 2^31 points or more.
FlatStencil flat_stencil(const DeltaStencil& st, const Grid& grid);

}  // namespace fsi::fluid
