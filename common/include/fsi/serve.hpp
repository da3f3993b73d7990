#pragma once
// The participant's command loop around a CoupledSolver (the rules are listed in
// coupled_solver.hpp): one copy for every participant program.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fsi/config.hpp"
#include "fsi/coupled_solver.hpp"
#include "fsi/exit_status.hpp"
#include "fsi/participant.hpp"
#include "fsi/program_args.hpp"

namespace fsi {

// The per-Advance rules without the transport (rules 1 and 3-6), for serve() and for
// in-process participants (coupler/local_participant.hpp). Throws what the solver throws, and
// UserError for a command that breaks the protocol or for a window that does not start at
// the solver's time.
class AdvanceRules {
 public:
  AdvanceRules(CoupledSolver& solver, std::string name);
  // Rule 1, before the incoming data are taken.
  void begin(const AdvanceCommand& a);
  // Rules 3-6 once incoming() holds the data (`received` points carry the partner's values);
  // fills the report's window, iteration, substeps, suggested_dt and metrics.
  void run(const AdvanceCommand& a, std::size_t received, DoneReport& report);
  const std::string& name() const { return name_; }

 private:
  CoupledSolver& solver_;
  std::string name_;
  std::uint64_t plan_window_ = ~0ull;   // window the substep plan belongs to
  SubstepPlan plan_{};
  std::uint64_t saved_window_ = ~0ull;  // window whose iteration-0 state save() holds
};

// Serves the coupler's commands until Stop (collective over link.comm()). Returns the exit
// status (exit_status.hpp); after an error the coupler got the Error reply. Throws PeerFailure
// when the coupler died (run_participant turns that into the dead-peer exit). After an error,
// *error (when given) holds the message the coupler got.
// A failed Checkpoint or Restore throws ServeAbort after the Error reply instead: the coupler
// then ends without stopping the other programs, so the process must not wait in MPI_Finalize.
int serve(Participant& link, CoupledSolver& solver, const std::string& name,
          std::string* error = nullptr);

struct ServeAbort : std::runtime_error {
  ServeAbort(const std::string& message, ExitStatus s) : std::runtime_error(message), status(s) {}
  ExitStatus status;
};

struct ParticipantSpec {
  std::string name;  // participant name (its section in the scene)
  std::string role;  // Hello.role
  std::vector<std::string> capabilities;
};
using SolverFactory = std::function<std::unique_ptr<CoupledSolver>(Participant& link)>;

// The coupled program after validation: MPI session, join the run (join_run.hpp), build the
// solver on the participant's ranks, serve. A failed command's message is printed before MPI
// shuts down; a dead coupler, or a UserError while joining or building the solver, ends the
// process through exit_without_finalize (dead-peer or user-error status).
int run_participant(const ProgramArgs& args, const config::Scene& scene, const ParticipantSpec& spec,
                    const SolverFactory& make_solver);

}  // namespace fsi
