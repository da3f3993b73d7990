// Aitken dynamic relaxation (Kuettler & Wall 2008, eq. 44):
// omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2, omega_0 = initial.
#include <vector>

#include "acceleration_methods.hpp"
#include "scheme_bytes.hpp"

namespace fsi::coupling {
namespace {

class Aitken final : public Acceleration {
 public:
  explicit Aitken(double initial_omega) : initial_omega_(initial_omega) {}
  std::string name() const override { return "aitken"; }

  void compute(int iteration, std::span<const double> x, std::span<const double> h,
               std::span<double> next) override {
    const std::size_t n = x.size();
    if (r_prev_.size() != n) {  // point set changed: no history (allocates only then)
      r_prev_.assign(n, 0.0);
      iteration = 0;
    }
    if (iteration == 0) {
      omega_ = initial_omega_;
    } else {
      double num = 0.0;
      double den = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double dr = (h[i] - x[i]) - r_prev_[i];
        num += r_prev_[i] * dr;
        den += dr * dr;
      }
      if (den > 0.0) omega_ = -omega_ * num / den;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double r = h[i] - x[i];
      next[i] = x[i] + omega_ * r;
      r_prev_[i] = r;
    }
  }
  void window_done() override {}

  std::string save() const override {
    std::string out;
    bytes::put(out, omega_);
    bytes::put_vector(out, r_prev_);
    return out;
  }
  void load(const std::string& in) override {
    std::size_t off = 0;
    omega_ = bytes::get<double>(in, off);
    r_prev_ = bytes::get_vector<double>(in, off);
  }

 private:
  double initial_omega_;
  double omega_ = 0.0;
  std::vector<double> r_prev_;
};

}  // namespace

std::unique_ptr<Acceleration> make_aitken(double initial_omega) {
  return std::make_unique<Aitken>(initial_omega);
}

}  // namespace fsi::coupling
