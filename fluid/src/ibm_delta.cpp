#include "fluid/ibm_delta.hpp"

namespace fsi::fluid {

DeltaTriple delta_triple(const Grid& grid, bool periodic, double x, int d, bool face) {
  DeltaTriple t;
  // Global 1-based position: faces G sit at GΔ, centres G at (G − ½)Δ, G = 1..N inside.
  const double s = x / grid.spacing + (face ? 0.0 : 0.5);
  const long g0 = std::lround(s);
  const int n = grid.n_global[d];
  for (int m = 0; m < 3; ++m) {
    long g = g0 - 1 + m;
    t.weight[m] = roma_phi(double(g) - s);
    if (periodic)
      g = ((g - 1) % n + n) % n + 1;
    else if (g < 1 || g > n || (face && g == n))
      g = -1;  // outside, or the boundary face x = L (its value is the boundary condition's)
    const long local = g < 0 ? -1 : g - grid.offset[d];
    t.index[m] = (local >= 1 && local <= grid.n_local[d]) ? int(local) : -1;
    t.any = t.any || t.index[m] >= 0;
  }
  return t;
}

DeltaStencil delta_stencil(const DeltaTriple& x, const DeltaTriple& y, const DeltaTriple& z) {
  DeltaStencil st;
  const DeltaTriple* t[3] = {&x, &y, &z};
  for (int d = 0; d < 3; ++d) {
    st.index[d] = t[d]->index;
    st.weight[d] = t[d]->weight;
  }
  st.touches = x.any && y.any && z.any;
  return st;
}

DeltaStencil delta_stencil(const Grid& grid, const std::array<bool, 3>& periodic,
                           const std::array<double, 3>& x, int staggered) {
  return delta_stencil(delta_triple(grid, periodic[0], x[0], 0, staggered == 0),
                       delta_triple(grid, periodic[1], x[1], 1, staggered == 1),
                       delta_triple(grid, periodic[2], x[2], 2, staggered == 2));
}

}  // namespace fsi::fluid
