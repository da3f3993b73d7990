// Constant under-relaxation x_{k+1} = x_k + omega (H(x_k) - x_k); omega = 1 is "none".
#include <cstring>

#include "acceleration_methods.hpp"
#include "scheme_bytes.hpp"

namespace fsi::coupling {
namespace {

class ConstantRelaxation final : public Acceleration {
 public:
  ConstantRelaxation(double omega, std::string name) : omega_(omega), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  void compute(int, std::span<const double> x, std::span<const double> h,
               std::span<double> next) override {
    for (std::size_t i = 0; i < x.size(); ++i) next[i] = x[i] + omega_ * (h[i] - x[i]);
  }
  void window_done() override {}
  std::string save() const override { return {}; }
  void load(const std::string&) override {}

 private:
  double omega_;
  std::string name_;
};

}  // namespace

std::unique_ptr<Acceleration> make_constant_relaxation(double omega, const std::string& name) {
  return std::make_unique<ConstantRelaxation>(omega, name);
}

}  // namespace fsi::coupling
