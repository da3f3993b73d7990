// No allocation inside the window loop (shared/STYLE.md): after a warm-up window, run_window
// of every scheme with every acceleration allocates nothing for a fixed point set. A separate
// executable because it replaces the global operator new to count allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "oscillator_run.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace fsi::coupling;
using namespace fsi::coupling::testing;

TEST(SchemeAlloc, WindowLoopAllocatesNothing) {
  {  // the counter sees allocations
    const long before = g_allocations.load();
    std::vector<double> probe(100);
    EXPECT_GT(g_allocations.load() - before, 0);
  }
  OscillatorParams p;
  p.m1 = 0.1;
  p.k12 = 20.0;
  for (const auto& scheme : scheme_names()) {
    for (const char* acc : {"constant", "aitken", "iqn-ils"}) {
      SchemeSettings s = implicit_settings(acc, 1e-10);
      s.acceleration.relaxation = 0.3;
      s.extrapolation = std::string(acc) == "iqn-ils" ? 0 : 1;
      s.convergence.max_iterations = 300;
      OscillatorRun run(p, scheme, s);
      const double dt = 0.01;
      for (int w = 0; w < 3; ++w) run.coupling->run_window(w, w * dt, (w + 1) * dt, 0.0, dt / 2);
      const long before = g_allocations.load();
      int iterations = 0;
      for (int w = 3; w < 40; ++w)
        iterations += run.coupling->run_window(w, w * dt, (w + 1) * dt, 0.0, dt / 2).iterations;
      EXPECT_EQ(g_allocations.load() - before, 0) << scheme << " " << acc;
      EXPECT_GT(iterations, 0);
    }
  }
}
