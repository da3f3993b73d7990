#include "coupler/steady_watch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "fsi/error.hpp"

namespace fsi::coupling {

void SteadyWatch::reset(std::size_t capacity) {
  ring_.assign(std::max<std::size_t>(capacity, 2), Sample{});
  head_ = size_ = 0;
  change_ = std::numeric_limits<double>::quiet_NaN();
}

void SteadyWatch::push(const Sample& s) {
  if (ring_.empty()) reset(2);
  if (size_ == ring_.size()) {  // adaptive windows smaller than the guess: double, in order
    std::vector<Sample> grown(2 * ring_.size());
    for (std::size_t k = 0; k < size_; ++k) grown[k] = at(k);
    ring_.swap(grown);
    head_ = 0;
  }
  ring_[(head_ + size_) % ring_.size()] = s;
  ++size_;
}

void SteadyWatch::pop_front() {
  head_ = (head_ + 1) % ring_.size();
  --size_;
}

bool SteadyWatch::add(double t, double v, double span, double tolerance, double eps) {
  push({t, v});
  // Keep the newest sample at or before t − span (the reference) and everything after it.
  while (size_ >= 2 && at(1).t <= t - span + eps) pop_front();
  change_ = std::numeric_limits<double>::quiet_NaN();
  if (size_ < 2 || at(0).t > t - span + eps) return false;
  double lo = v, hi = v;  // the range over the span: a transient that rises and falls back is not steady
  bool finite = true;      // (a NaN in the span, e.g. the run's first exchange, is never steady)
  for (std::size_t k = 0; k < size_; ++k) {
    lo = std::min(lo, at(k).v);
    hi = std::max(hi, at(k).v);
    finite = finite && std::isfinite(at(k).v);
  }
  change_ = finite ? (hi - lo) / std::fabs(v) : std::numeric_limits<double>::quiet_NaN();
  return std::isfinite(change_) && change_ <= tolerance;
}

std::string SteadyWatch::save() const {
  std::ostringstream o;
  char buf[64];
  o << "steady " << ring_.size() << " " << size_;
  for (std::size_t k = 0; k < size_; ++k) {
    std::snprintf(buf, sizeof buf, " %a %a", at(k).t, at(k).v);
    o << buf;
  }
  return o.str();
}

void SteadyWatch::load(const std::string& line) {
  std::istringstream in(line);
  std::string magic;
  std::size_t capacity = 0, n = 0;
  in >> magic >> capacity >> n;
  if (magic != "steady" || !in || n > capacity) throw UserError("checkpoint coupler state: damaged steady-phase record");
  reset(capacity);
  for (std::size_t k = 0; k < n; ++k) {
    std::string t, v;
    in >> t >> v;
    if (!in) throw UserError("checkpoint coupler state: damaged steady-phase record");
    push({std::strtod(t.c_str(), nullptr), std::strtod(v.c_str(), nullptr)});
  }
}

}  // namespace fsi::coupling
