#include "coupler/local_participant.hpp"

#include "fsi/error.hpp"
#include "fsi/timer.hpp"

namespace fsi::coupling {

LocalParticipant::LocalParticipant(fsi::CoupledSolver& solver, std::string name)
    : solver_(solver), rules_(solver, std::move(name)) {}

void LocalParticipant::start_advance(const fsi::AdvanceCommand& command, const fsi::InterfaceData& in) {
  Stopwatch watch;
  watch.start();
  report_ = fsi::DoneReport{};
  rules_.begin(command);
  std::size_t received = in.size();
  if (solver_.by_id()) {
    selection_.update(in.ids(), solver_.owned_ids());
    received = fsi::select_by_id(in, selection_, solver_.owned_ids(), solver_.incoming(), fsi::MissingIds::Zero);
  } else {
    solver_.incoming() = in;  // same layout as last time: no allocation
  }
  rules_.run(command, received, report_);
  command_ = &command;
  watch.stop();
  report_.compute_seconds = watch.seconds();
}

fsi::DoneReport LocalParticipant::finish_advance(fsi::InterfaceData& out) {
  if (command_ == nullptr) throw UserError(name() + ": finish_advance() without start_advance()");
  out = solver_.outgoing(*command_);
  command_ = nullptr;
  return report_;
}

}  // namespace fsi::coupling
