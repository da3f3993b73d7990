#pragma once
// Steady state of one window metric over a time span: the test that ends a [[schedule]] phase
// early (steady_metric, phase_plan.hpp). The values of the last span are kept in a ring; a
// checkpoint saves them, so a restarted run ends the phase at the same window.
#include <cstddef>
#include <string>
#include <vector>

namespace fsi::coupling {

class SteadyWatch {
 public:
  // Forgets the values (a new phase); `capacity` = the windows a span holds (fixed windows), a
  // guess the ring grows past with adaptive ones.
  void reset(std::size_t capacity);
  // Adds the value v at window end t (s); true when a value at or before t − span exists and
  // the values since it (it included) span a range max − min ≤ tolerance · |v| (a span with a
  // non-finite value is never steady).
  bool add(double t, double v, double span, double tolerance, double eps);
  double last_change() const { return change_; }  // (max − min)/|v| of the last add (NaN before a span)
  std::string save() const;       // one line of hexfloats
  void load(const std::string&);  // throws UserError when damaged

 private:
  struct Sample {
    double t = 0.0, v = 0.0;
  };
  const Sample& at(std::size_t k) const { return ring_[(head_ + k) % ring_.size()]; }
  void push(const Sample& s);
  void pop_front();

  std::vector<Sample> ring_;
  std::size_t head_ = 0, size_ = 0;
  double change_ = 0.0;
};

}  // namespace fsi::coupling
