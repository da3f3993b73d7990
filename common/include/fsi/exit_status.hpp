#pragma once
// The exit statuses of every poroFSI program (fsi-coupler, fsi-fluid, fsi-solid, fsi-oscillator,
// coupled or standalone); the same table is in docs/protocol.md §6 and tools/fsi_run.py passes
// them through. run_program (program_args.hpp) maps the error types onto them.
namespace fsi {

enum class ExitStatus : int {
  Ok = 0,
  UserError = 1,           // bad input or environment (UserError): the message says what to fix
  VerificationFailed = 2,  // the run ended but a [[verification]] check failed (metrics.json)
  BlowUp = 3,              // numerical blow-up (BlowUpError): NaN/Inf, runaway values, divergence
  DeadPeer = 4,            // another program died, hangs or sent garbage (PeerFailure, watchdog)
  Internal = 5,            // a bug: an unexpected exception or a broken invariant
  Interrupted = 128,       // + signal number: 130 for SIGINT (Ctrl-C), 143 for SIGTERM
};

constexpr int exit_code(ExitStatus s) { return static_cast<int>(s); }
// 128 + signal, as a shell reports a process ended by that signal (130 SIGINT, 143 SIGTERM).
constexpr int interrupted_exit_code(int signal) { return exit_code(ExitStatus::Interrupted) + signal; }

}  // namespace fsi
