// Explicit schemes: each window once.
// serial-explicit: first advances with second's data from the last window (constant over the
// window: 1st order), then second with first's new data. parallel-explicit: both advance at
// once, each with the other's data from the last window.
#include <utility>

#include "scheme_kinds.hpp"

namespace fsi::coupling {
namespace {

class ExplicitScheme final : public CouplingScheme {
 public:
  ExplicitScheme(bool serial, const SchemeSettings& s, Participant& first, Participant& second)
      : CouplingScheme(s, first, second), serial_(serial) {}
  std::string name() const override { return serial_ ? "serial-explicit" : "parallel-explicit"; }
  bool implicit() const override { return false; }

 protected:
  void advance(const fsi::AdvanceCommand& r1, const fsi::AdvanceCommand& r2, WindowStats& stats) override {
    if (serial_) {
      start(first_, r1, last_second_);
      finish(first_, out_first_, stats.first, r1, Sender::First);
      start(second_, r2, out_first_);
      finish(second_, out_second_, stats.second, r2, Sender::Second);
    } else {
      start(first_, r1, last_second_);
      start(second_, r2, last_first_);
      finish(first_, out_first_, stats.first, r1, Sender::First);
      finish(second_, out_second_, stats.second, r2, Sender::Second);
    }
    std::swap(last_first_, out_first_);
    std::swap(last_second_, out_second_);
  }

 private:
  bool serial_;
  InterfaceData out_first_;  // buffers reused window after window
  InterfaceData out_second_;
};

}  // namespace

std::unique_ptr<CouplingScheme> make_explicit_scheme(bool serial, const SchemeSettings& settings,
                                                     Participant& first, Participant& second) {
  return std::make_unique<ExplicitScheme>(serial, settings, first, second);
}

}  // namespace fsi::coupling
