#include "fluid/ibm_stencil.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "fluid/ibm_delta.hpp"

namespace fsi::fluid {

VelocityStencil velocity_stencil(const Grid& grid, const std::array<bool, 3>& periodic,
                                 const std::array<double, 3>& x) {
  // Field's layout: x fastest, one ghost layer per side.
  const std::size_t sy = std::size_t(grid.n_local[0]) + 2, sz = sy * (std::size_t(grid.n_local[1]) + 2);
  const std::size_t points = sz * (std::size_t(grid.n_local[2]) + 2);
  if (points > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error("velocity_stencil: a block of " + std::to_string(points) +
                            " points does not fit 32-bit offsets");
  const std::array<std::size_t, 3> stride{1, sy, sz};
  VelocityStencil st;
  // Centre triples from the cell-centre stencil, face triple along d from the stencil of
  // component d (its other directions are centre triples again).
  const DeltaStencil centre = delta_stencil(grid, periodic, x, -1);
  for (int d = 0; d < 3; ++d) {
    const DeltaStencil face = delta_stencil(grid, periodic, x, d);
    st.touches = st.touches || face.touches;
    for (int kind = 0; kind < 2; ++kind) {
      const DeltaStencil& src = kind == 0 ? centre : face;
      for (int m = 0; m < 3; ++m) {
        const int i = src.index[std::size_t(d)][std::size_t(m)];
        const bool own = i >= 0;
        st.weight[std::size_t(kind)][std::size_t(d)][std::size_t(m)] =
            own ? src.weight[std::size_t(d)][std::size_t(m)] : 0.0;
        st.offset[std::size_t(kind)][std::size_t(d)][std::size_t(m)] =
            own ? std::int32_t(std::size_t(i) * stride[std::size_t(d)]) : 0;
      }
    }
  }
  return st;
}

}  // namespace fsi::fluid
