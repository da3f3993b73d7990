#pragma once
// How a participant program joins the coupled run its launcher started: transport options from
// the environment (FSI_ENDPOINT, FSI_RUN_TOKEN), the command line (--launch) and the scene
// (run.peer_timeout), then Participant::bootstrap. Shared by fsi-fluid, fsi-solid and
// fsi-oscillator. Call inside an MpiSession.
#include <string>
#include <vector>

#include "fsi/config.hpp"
#include "fsi/participant.hpp"
#include "fsi/program_args.hpp"

namespace fsi {

// Throws UserError when no coupler answers as a coupled participant (program started alone on
// a scene with [coupling]), PeerFailure as Participant::bootstrap does.
Participant join_coupled_run(const ProgramArgs& args, const config::Scene& scene, const std::string& name,
                             const std::string& role, std::vector<std::string> capabilities);

}  // namespace fsi
