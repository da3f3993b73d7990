// fsi-oscillator: one mass of the verification oscillator as a coupled participant
// (oscillator/include/oscillator/oscillator_solver.hpp, served by fsi::serve).
#include <filesystem>
#include <memory>

#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/program_args.hpp"
#include "fsi/serve.hpp"
#include "oscillator/oscillator_solver.hpp"
#include "oscillator_schema.hpp"

int main(int argc, char** argv) {
  return fsi::run_program(argc, argv, [&](const fsi::ProgramArgs& args) {
    if (args.name.empty()) throw fsi::UserError("fsi-oscillator needs --name PARTICIPANT");
    auto scene = fsi::config::Scene::load(args.scene, args.overrides);
    scene.validate(fsi::config::common_schema(), {"*"});
    scene.validate(fsi::oscillator::oscillator_schema(args.name), {"*"});
    const auto params = fsi::oscillator::oscillator_params(scene);
    if (args.check) {
      if (!args.resolved_file.empty()) fsi::write_file_atomic(args.resolved_file, scene.to_toml());
      return 0;
    }
    const auto own = scene.table(args.name);
    return fsi::run_participant(
        args, scene, {args.name, "oscillator", {"implicit", "checkpoint"}}, [&](fsi::Participant& link) {
          fsi::oscillator::OscillatorOutput out;
          out.write_files = link.rank() == 0;
          out.write_trajectory = own.boolean("trajectory");
          if (link.rank() == 0) out.trajectory = std::filesystem::path(args.out_dir) / (args.name + ".csv");
          return std::make_unique<fsi::oscillator::OscillatorSolver>(params, int(own.integer("mass")), args.name, out);
        });
  });
}
