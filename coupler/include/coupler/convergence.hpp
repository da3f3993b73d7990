#pragma once
// Convergence measures of implicit coupling (one per exchanged field): the residual of the
// fixed-point iteration r = H(x) - x is measured as an RMS norm over the field's values.
// A window is converged when every measure of every field is satisfied and the minimum number
// of iterations is reached.
#include <span>
#include <string>

#include "fsi/error.hpp"

namespace fsi::coupling {

// A window did not converge within max_iterations (and the scene did not ask to continue).
class ConvergenceError : public fsi::UserError {
 public:
  using fsi::UserError::UserError;
};

struct ResidualNorms {
  double absolute = 0.0;  // RMS of (H(x) - x), in the field's unit
  double relative = 0.0;  // |H(x) - x| / |H(x)| (0 when both are 0)
};

ResidualNorms residual_norms(std::span<const double> input, std::span<const double> output);

// Both limits apply when > 0 (0 = not used); at least one must be > 0.
struct ConvergenceCriteria {
  double absolute_limit = 0.0;   // in the field's unit (RMS)
  double relative_limit = 1e-8;  // dimensionless
  int min_iterations = 1;
  int max_iterations = 50;

  bool satisfied(const ResidualNorms& r) const {
    return (absolute_limit <= 0.0 || r.absolute <= absolute_limit) &&
           (relative_limit <= 0.0 || r.relative <= relative_limit);
  }
};

}  // namespace fsi::coupling
