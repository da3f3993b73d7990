#pragma once
// The command line every poroFSI program shares:
//   PROGRAM SCENE [--out DIR] [--set key=value]... [--name NAME] [--check] [--resolved FILE]
//                 [--restart DIR] [--launch mpmd|separate] [--plan]
// --check validates SCENE with the program's schema and exits (0 = valid); with --resolved FILE
// it also writes the resolved scene there (the launcher chains these, see tools/fsi_run.py).
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace fsi {

struct ProgramArgs {
  std::string program;                 // argv[0] basename
  std::string scene;                   // scene file
  std::string out_dir = ".";           // output directory (created by the launcher)
  std::vector<std::string> overrides;  // --set key=value
  std::string name;                    // participant name (its section in the scene)
  bool check = false;
  std::string resolved_file;           // --resolved
  std::string restart_dir;             // --restart
  std::string launch;                  // --launch (empty = from the scene)
  bool plan = false;                   // --plan (coupler: print the launch plan as JSON)
};

// Throws UserError with a usage line on a malformed command line.
ProgramArgs parse_program_args(int argc, char** argv);

// Runs body and turns errors into a clear message on stderr and the exit status of
// exit_status.hpp (UserError: user error, BlowUpError: blow-up, PeerFailure: dead peer, any other
// exception: internal). Use as: int main(int c, char** v) { return run_program(c, v, body); }
int run_program(int argc, char** argv, const std::function<int(const ProgramArgs&)>& body);

}  // namespace fsi
