#pragma once
// The progress line of a standalone run (fsi-fluid or fsi-solid without a coupler), in the
// coupler's format: simulated time of the end time, step, steps per wall second, ETA. Printed at
// most every `interval` wall seconds (0 = every update) and always on the last update.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "fsi/timer.hpp"

namespace fsi {

class ProgressLine {
 public:
  // t_start, step_start: where this run starts (a restart continues from a checkpoint). A run
  // bounded by a step count instead of t_end gives step_end > 0 (the ETA then counts steps).
  ProgressLine(std::string program, double t_start, std::int64_t step_start, double t_end, double interval,
               std::int64_t step_end = 0)
      : program_(std::move(program)), t_start_(t_start), t_end_(t_end), interval_(interval),
        start_(wall_seconds()), last_print_(start_), step_start_(step_start), step_end_(step_end) {}
  // t: simulated time reached (s); step: the step counter there; last: the final update.
  void update(double t, std::int64_t step, bool last = false) {
    const double now = wall_seconds();
    if (!last && now - last_print_ < interval_) return;
    if (last && step == printed_step_) return;  // the final state is already on screen
    last_print_ = now;
    printed_step_ = step;
    const double elapsed = std::max(now - start_, 1e-9);
    const bool by_steps = step_end_ > 0;
    const double done = std::max(1e-300, by_steps ? double(step - step_start_) : t - t_start_);
    const double todo = std::max(0.0, by_steps ? double(step_end_ - step) : t_end_ - t);
    const double rate = double(step - step_start_) / elapsed, eta = last ? 0.0 : elapsed * todo / done;
    if (by_steps)
      std::printf("[%s] t = %.6g s  step %lld / %lld  %.3g steps/s  ETA %.0f s\n", program_.c_str(), t,
                  static_cast<long long>(step), static_cast<long long>(step_end_), rate, eta);
    else
      std::printf("[%s] t = %.6g / %.6g s  step %lld  %.3g steps/s  ETA %.0f s\n", program_.c_str(), t, t_end_,
                  static_cast<long long>(step), rate, eta);
    std::fflush(stdout);
  }

 private:
  std::string program_;
  double t_start_, t_end_, interval_, start_, last_print_;
  std::int64_t step_start_, step_end_, printed_step_ = -1;
};

}  // namespace fsi
