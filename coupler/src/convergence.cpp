#include "coupler/convergence.hpp"

#include <cmath>

namespace fsi::coupling {

ResidualNorms residual_norms(std::span<const double> input, std::span<const double> output) {
  FSI_ASSERT(input.size() == output.size());
  double r2 = 0.0;
  double h2 = 0.0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    const double r = output[i] - input[i];
    r2 += r * r;
    h2 += output[i] * output[i];
  }
  ResidualNorms n;
  if (input.empty()) return n;
  n.absolute = std::sqrt(r2 / double(input.size()));
  // Relative: |r| / |H(x)|; exactly zero residual is converged even when H(x) = 0.
  n.relative = r2 == 0.0 ? 0.0 : (h2 == 0.0 ? INFINITY : std::sqrt(r2 / h2));
  return n;
}

}  // namespace fsi::coupling
