#pragma once
#include <chrono>
#include <ctime>

namespace fsi {

// Wall-clock stopwatch accumulating over start/stop pairs.
class Stopwatch {
 public:
  void start() { t0_ = clock::now(); }
  void stop() { total_ += std::chrono::duration<double>(clock::now() - t0_).count(); }
  double seconds() const { return total_; }

 private:
  using clock = std::chrono::steady_clock;
  clock::time_point t0_{};
  double total_ = 0.0;
};

// CPU time used by this process so far (user + system), seconds.
inline double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace fsi
