#pragma once
// Test helper: the partitioned oscillator (mass 2 first, mass 1 second) run by a scheme.
#include <memory>
#include <string>
#include <vector>

#include "coupler/scheme.hpp"
#include "oscillator/exact.hpp"
#include "oscillator/oscillator_participant.hpp"

namespace fsi::coupling::testing {

using fsi::oscillator::OscillatorExact;
using fsi::oscillator::OscillatorParams;
using fsi::oscillator::OscillatorState;

struct OscillatorRun {
  OscillatorRun(const OscillatorParams& p, const std::string& scheme, const SchemeSettings& s)
      : mass2(p, 2), mass1(p, 1), coupling(make_scheme(scheme, s, mass2, mass1)) {}
  oscillator::OscillatorParticipant mass2;  // first (fluid-like): receives x1, sends force
  oscillator::OscillatorParticipant mass1;  // second (solid-like): receives force, sends x1
  std::unique_ptr<CouplingScheme> coupling;

  OscillatorState state() const {
    return {{mass1.mass().position(), mass2.mass().position()},
            {mass1.mass().velocity(), mass2.mass().velocity()}};
  }
};

inline SchemeSettings implicit_settings(const std::string& acceleration, double rel = 1e-12) {
  SchemeSettings s;
  s.acceleration.method = acceleration;
  s.convergence.relative_limit = rel;
  s.convergence.max_iterations = 200;
  return s;
}

struct RunResult {
  OscillatorState state;
  double max_error = 0.0;  // max over window ends of |x - x_exact| (both masses), m
  std::vector<WindowStats> stats;
};

// Runs [0, T] with windows of size dt and the given substeps; errors against the exact solution.
inline RunResult run_oscillator(const OscillatorParams& p, const std::string& scheme,
                                const SchemeSettings& s, double T, int windows, int k_first = 1,
                                int k_second = 1) {
  OscillatorRun run(p, scheme, s);
  const OscillatorExact exact(p);
  RunResult out;
  const double dt = T / windows;
  for (int w = 0; w < windows; ++w) {
    const double t0 = dt * w;
    const double t1 = w + 1 == windows ? T : dt * (w + 1);
    out.stats.push_back(run.coupling->run_window(w, t0, t1, dt / k_first, dt / k_second));
    const auto e = exact.at(t1);
    const auto c = run.state();
    out.max_error = std::max({out.max_error, std::abs(c.x[0] - e.x[0]), std::abs(c.x[1] - e.x[1])});
  }
  out.state = run.state();
  return out;
}

inline double mean_iterations(const RunResult& r) {
  double sum = 0.0;
  for (const auto& s : r.stats) sum += s.iterations;
  return sum / double(r.stats.size());
}

}  // namespace fsi::coupling::testing
