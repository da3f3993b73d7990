#include "fsi/join_run.hpp"

#include "fsi/error.hpp"

namespace fsi {

Participant join_coupled_run(const ProgramArgs& args, const config::Scene& scene, const std::string& name,
                             const std::string& role, std::vector<std::string> capabilities) {
  TransportOptions opt;
  opt.name = name;
  opt.role = role;
  opt.apply_environment();
  if (!args.launch.empty()) opt.launch = parse_launch_mode(args.launch);
  opt.peer_timeout_s = scene.table("run").real("peer_timeout");
  opt.capabilities = std::move(capabilities);
  Participant link = Participant::bootstrap(opt);
  if (!link.coupled())
    throw UserError("the scene has [coupling]: " + args.program +
                    " joins a coupled run started by ./fsi run (no coupler found)");
  return link;
}

}  // namespace fsi
