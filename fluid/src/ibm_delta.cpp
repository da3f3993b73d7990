#include "fluid/ibm_delta.hpp"

namespace fsi::fluid {

DeltaStencil delta_stencil(const Grid& grid, const std::array<bool, 3>& periodic,
                           const std::array<double, 3>& x, int staggered) {
  DeltaStencil st;
  int touched_dirs = 0;
  for (int d = 0; d < 3; ++d) {
    // Global 1-based position: faces G sit at GΔ, centres G at (G − ½)Δ, G = 1..N inside.
    const double s = x[d] / grid.spacing + (staggered == d ? 0.0 : 0.5);
    const long g0 = std::lround(s);
    const int n = grid.n_global[d];
    bool any = false;
    for (int m = 0; m < 3; ++m) {
      long g = g0 - 1 + m;
      st.weight[d][m] = roma_phi(double(g) - s);
      if (periodic[d])
        g = ((g - 1) % n + n) % n + 1;
      else if (g < 1 || g > n || (staggered == d && g == n))
        g = -1;  // outside, or the boundary face x = L (its value is the boundary condition's)
      const long local = g < 0 ? -1 : g - grid.offset[d];
      st.index[d][m] = (local >= 1 && local <= grid.n_local[d]) ? int(local) : -1;
      any = any || st.index[d][m] >= 0;
    }
    touched_dirs += any;
  }
  st.touches = touched_dirs == 3;
  return st;
}

}  // namespace fsi::fluid
