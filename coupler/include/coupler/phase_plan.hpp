#pragma once
// The schedule as the driver uses it: the settings in force at each time (shared/DESIGN.md §3:
// a phase is skipped work, not a flag checked in a hot loop).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "coupler/scheme.hpp"
#include "fsi/config.hpp"

namespace fsi::coupling {

struct Phase {
  std::string name;
  double start = 0.0;  // s
  std::string scheme_name;
  SchemeSettings scheme;
  int substeps_first = 1;
  int substeps_second = 1;
  // participant name -> settings sent to it when the phase starts ("NAME.key=value" entries)
  std::map<std::string, std::map<std::string, std::string>> settings;
  // Ends this phase before the next start once a window metric is steady (steady_metric): its
  // range over the last `span` at most `tolerance` times its value. participant empty: no such end.
  struct SteadyEnd {
    std::string participant, key;  // the metric "participant.key" (a history.csv column)
    double tolerance = 0.0;
    double span = 0.0;  // s
  } steady;
  std::optional<fsi::config::Table> source;  // the [[schedule]] entry (its errors name file:line)
};

// Phase 0 comes from [coupling]; each [[schedule]] entry starts a later one. Validates names
// (unknown scheme/acceleration -> UserError with file:line) and that starts increase.
std::vector<Phase> make_phases(const fsi::config::Scene& scene);

// Ends phase p at the window edge t: phase p + 1 starts at t, every later phase and t_end move
// forward by the same time (with fixed windows, whole windows: starts stay on window edges). The
// last phase ending early ends the run. Returns the time saved, s.
double bring_forward(std::vector<Phase>& phases, std::size_t p, double t, double& t_end, double window, bool adaptive);

// Index of the phase in force at time t (the last whose start <= t, with a tiny tolerance).
std::size_t phase_at(const std::vector<Phase>& phases, double t);

}  // namespace fsi::coupling
