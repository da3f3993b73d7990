#pragma once
// The schedule as the driver uses it: the settings in force at each time (shared/DESIGN.md §3:
// a phase is skipped work, not a flag checked in a hot loop).
#include <map>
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
};

// Phase 0 comes from [coupling]; each [[schedule]] entry starts a later one. Validates names
// (unknown scheme/acceleration -> UserError with file:line) and that starts increase.
std::vector<Phase> make_phases(const fsi::config::Scene& scene);

// Index of the phase in force at time t (the last whose start <= t, with a tiny tolerance).
std::size_t phase_at(const std::vector<Phase>& phases, double t);

}  // namespace fsi::coupling
