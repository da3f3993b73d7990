#pragma once
// The coupler program's driver: registration, the window loop (phases, schemes, sub-cycling),
// history.csv, progress, checkpoints and restart, the final time breakdown and metrics.json.
#include <string>

#include "fsi/config.hpp"
#include "fsi/program_args.hpp"

namespace fsi::coupling {

struct LaunchPlan {
  bool standalone = false;  // one participant and no [coupling]: it runs alone
  std::string launch;       // mpmd | separate
  std::string json() const;
  std::vector<std::vector<std::string>> participants;  // name, program, ranks, role
};

// Validates the shared and coupler sections (participant sections are checked by their own
// programs) and returns the launch plan. Throws UserError.
LaunchPlan check_scene(fsi::config::Scene& scene);

// Runs the coupled scene to its end (or throws). Returns the process exit code.
int run_coupler(const fsi::config::Scene& scene, const fsi::ProgramArgs& args);

}  // namespace fsi::coupling
