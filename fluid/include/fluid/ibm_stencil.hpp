#pragma once
// The delta support of one forcing point for the three velocity components at once, laid out for
// the forcing loops of ImmersedBoundary (ibm.hpp), which interpolate and spread every marker
// 2–3 times per RK3 substep. Per direction it keeps the centre triple and the face triple of
// delta_stencil() (component c takes the face triple along c and the centre triple along the
// other two), with the local indices premultiplied by the field strides, so a point is
// ox + oy + oz. Points this rank does not own carry weight 0 and offset 0 (a ghost point, read
// or incremented by exactly 0), so the 27-point loops have no branches and no index arithmetic;
// the sums are DeltaStencil's term for term, in the same order (tests/unit/fluid_ibm).
// 216 bytes per point instead of 3 × 112 for three DeltaStencils.
#include <array>
#include <cstddef>
#include <cstdint>

#include "fluid/field.hpp"
#include "fluid/grid.hpp"

namespace fsi::fluid {

struct VelocityStencil {
  using Triple = std::array<double, 3>;
  using Offsets = std::array<std::int32_t, 3>;
  std::array<std::array<Triple, 3>, 2> weight{};   // [0 centre, 1 face][direction][point] φ(r)
  std::array<std::array<Offsets, 3>, 2> offset{};  // same, local index × stride (0 where not owned)
  bool touches = false;  // some component's support has a point on this rank

  // out[c] = Σ u_c φφφ over the points this rank owns (partial interpolation Σ u_c δ Δ³).
  void interpolate(const Velocity& u, double* out) const {
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      const double* f = u[c].data();
      visit(c, [&](std::int32_t p, double w) { s += f[p] * w; });
      out[c] = s;
    }
  }
  // u_c += value[c] φφφ at the points this rank owns.
  void spread(Velocity& u, const double* value) const {
    for (int c = 0; c < 3; ++c) {
      double* f = u[c].data();
      const double v = value[c];
      visit(c, [&](std::int32_t p, double w) { f[p] += v * w; });
    }
  }

 private:
  // visit(point offset, φφφ) over the 27 points of component c, z outermost (DeltaStencil's order).
  template <class Visit>
  void visit(int c, Visit&& op) const {
    const Triple& wx = weight[c == 0][0];
    const Triple& wy = weight[c == 1][1];
    const Triple& wz = weight[c == 2][2];
    const Offsets& ox = offset[c == 0][0];
    const Offsets& oy = offset[c == 1][1];
    const Offsets& oz = offset[c == 2][2];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) {
        const double wjk = wz[std::size_t(k)] * wy[std::size_t(j)];
        const std::int32_t base = oz[std::size_t(k)] + oy[std::size_t(j)];
        for (int i = 0; i < 3; ++i) op(base + ox[std::size_t(i)], wx[std::size_t(i)] * wjk);
      }
  }
};

// The stencil of point x (m, any periodic image) on this rank's block, for Fields of the block's
// shape (grid.n_local plus one ghost layer per side). Throws std::length_error if the block has
// 2^31 points or more.
VelocityStencil velocity_stencil(const Grid& grid, const std::array<bool, 3>& periodic,
                                 const std::array<double, 3>& x);

}  // namespace fsi::fluid
