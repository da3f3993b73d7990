#include "fluid/ibm_stencil.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace fsi::fluid {

FlatStencil flat_stencil(const DeltaStencil& st, const Grid& grid) {
  // Field's layout: x fastest, one ghost layer per side.
  const std::size_t sy = std::size_t(grid.n_local[0]) + 2, sz = sy * (std::size_t(grid.n_local[1]) + 2);
  const std::size_t points = sz * (std::size_t(grid.n_local[2]) + 2);
  if (points > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error("flat_stencil: a block of " + std::to_string(points) +
                            " points does not fit 32-bit offsets");
  const std::array<std::size_t, 3> stride{1, sy, sz};
  FlatStencil f;
  for (std::size_t d = 0; d < 3; ++d)
    for (std::size_t m = 0; m < 3; ++m) {
      const int i = st.index[d][m];
      f.weight[d][m] = i >= 0 ? st.weight[d][m] : 0.0;
      f.offset[d][m] = i >= 0 ? std::int32_t(std::size_t(i) * stride[d]) : 0;
    }
  return f;
}

}  // namespace fsi::fluid
