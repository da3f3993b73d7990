#pragma once
// Accelerations of the implicit fixed-point iteration x_{k+1} = A(x_k, H(x_k)) over one
// coupling window (shared/STYLE.md: small strategy classes picked by name).
// x is the flat vector of the accelerated interface values, already scaled per field by the
// scheme (so that positions and forces weigh alike). Methods:
// - constant: x_{k+1} = x_k + omega r_k, r_k = H(x_k) - x_k.
// - aitken (Kuettler & Wall 2008): omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) /
//   |r_k - r_{k-1}|^2, omega_0 = initial relaxation in every window.
// - iqn-ils (Degroote et al. 2009): V = [r_k - r_i], W = [H(x_k) - H(x_i)] over this window's
//   iterations and those of up to `reuse_windows` previous windows; columns whose QR diagonal
//   falls below filter_limit * column norm are dropped (nearly dependent); alpha = argmin
//   |V alpha + r_k|, x_{k+1} = H(x_k) + W alpha. Without columns: constant relaxation.
//   History is dropped when the vector size changes (the point set changed).
#include <memory>
#include <span>
#include <string>

namespace fsi::coupling {

struct AccelerationSettings {
  std::string method = "iqn-ils";  // none | constant | aitken | iqn-ils
  double relaxation = 0.5;         // constant factor; first-iteration factor of aitken/iqn-ils
  int reuse_windows = 8;           // iqn-ils: previous windows whose columns are kept
  double filter_limit = 1e-8;      // iqn-ils: QR filter threshold (relative)
  int max_columns = 100;           // iqn-ils: cap on columns (oldest dropped first)
};

class Acceleration {
 public:
  virtual ~Acceleration() = default;
  virtual std::string name() const = 0;
  // Next input from the input x and output h = H(x) of iteration `iteration` (0-based) of the
  // current window. Sizes are equal; `next` has the same size.
  virtual void compute(int iteration, std::span<const double> x, std::span<const double> h,
                       std::span<double> next) = 0;
  // The window converged: keep what should be reused and start the next window afresh.
  virtual void window_done() = 0;
  // The scheme changed its scaling between windows: value i of stored vectors is multiplied by
  // factor[i] (old scale / new scale) so that kept history matches the new scaling.
  virtual void rescale(std::span<const double> factor) { (void)factor; }
  // Columns currently held (iqn-ils; 0 otherwise), for tests and logs.
  virtual int columns() const { return 0; }
  // State for checkpoints, bitwise exact.
  virtual std::string save() const = 0;
  virtual void load(const std::string& bytes) = 0;
};

// Throws fsi::UserError for an unknown method, naming the valid ones.
std::unique_ptr<Acceleration> make_acceleration(const AccelerationSettings& settings);

}  // namespace fsi::coupling
