#pragma once
// A fsi::CoupledSolver as the coupling schemes' Participant in the same process, with the same
// per-Advance rules as fsi::serve (fsi::AdvanceRules): save/restore, settings, window-start
// check, substeps. Replicated solvers get the incoming set as it is; by-id solvers the entries
// of their owned ids (zeros for ids the partner did not send). Used by the unit tests to couple
// solvers without a transport.
#include <string>

#include "coupler/scheme_participant.hpp"
#include "fsi/coupled_solver.hpp"
#include "fsi/serve.hpp"

namespace fsi::coupling {

class LocalParticipant final : public Participant {
 public:
  LocalParticipant(fsi::CoupledSolver& solver, std::string name);
  std::string name() const override { return rules_.name(); }
  // Runs the whole Advance (errors are thrown here).
  void start_advance(const fsi::AdvanceCommand& command, const fsi::InterfaceData& in) override;
  fsi::DoneReport finish_advance(fsi::InterfaceData& out) override;

 private:
  fsi::CoupledSolver& solver_;
  fsi::AdvanceRules rules_;
  fsi::IdSelection selection_;
  const fsi::AdvanceCommand* command_ = nullptr;  // of the started Advance
  fsi::DoneReport report_;
};

}  // namespace fsi::coupling
