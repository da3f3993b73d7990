#include "fsi/program_args.hpp"

#include <filesystem>
#include <iostream>

#include "fsi/error.hpp"
#include "fsi/exit_status.hpp"

namespace fsi {

ProgramArgs parse_program_args(int argc, char** argv) {
  ProgramArgs a;
  a.program = std::filesystem::path(argc > 0 ? argv[0] : "fsi").filename().string();
  const std::string usage = "usage: " + a.program +
                            " SCENE [--out DIR] [--set key=value]... [--name NAME] [--check] [--resolved FILE] "
                            "[--restart DIR] [--launch mpmd|separate] [--plan]";
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw UserError(std::string(argv[i]) + " needs a value\n" + usage);
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--out") a.out_dir = value(i);
    else if (s == "--set") a.overrides.push_back(value(i));
    else if (s == "--name") a.name = value(i);
    else if (s == "--check") a.check = true;
    else if (s == "--resolved") a.resolved_file = value(i);
    else if (s == "--restart") a.restart_dir = value(i);
    else if (s == "--launch") a.launch = value(i);
    else if (s == "--plan") a.plan = true;
    else if (s == "-h" || s == "--help") throw UserError(usage);
    else if (!s.empty() && s[0] == '-') throw UserError("unknown option '" + s + "'\n" + usage);
    else if (a.scene.empty()) a.scene = s;
    else throw UserError("unexpected argument '" + s + "'\n" + usage);
  }
  if (a.scene.empty()) throw UserError("no scene file given\n" + usage);
  if (!a.launch.empty() && a.launch != "mpmd" && a.launch != "separate")
    throw UserError("--launch must be mpmd or separate, not '" + a.launch + "'");
  return a;
}

int run_program(int argc, char** argv, const std::function<int(const ProgramArgs&)>& body) {
  std::string program = argc > 0 ? std::filesystem::path(argv[0]).filename().string() : "fsi";
  try {
    return body(parse_program_args(argc, argv));
  } catch (const UserError& e) {
    std::cerr << program << ": error: " << e.what() << std::endl;
    return exit_code(ExitStatus::UserError);
  } catch (const BlowUpError& e) {
    std::cerr << program << ": blow-up: " << e.what() << std::endl;
    return exit_code(ExitStatus::BlowUp);
  } catch (const PeerFailure& e) {
    std::cerr << program << ": peer failure: " << e.what() << std::endl;
    return exit_code(ExitStatus::DeadPeer);
  } catch (const std::exception& e) {
    std::cerr << program << ": internal error: " << e.what() << std::endl;
    return exit_code(ExitStatus::Internal);
  }
}

}  // namespace fsi
