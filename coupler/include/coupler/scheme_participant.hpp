#pragma once
// The coupler's view of one participant, independent of transport (shared/DESIGN.md §3), in the
// protocol's own types (fsi/commands.hpp, fsi/interface_data.hpp). PeerParticipant is backed by
// the transport's PeerLink; LocalParticipant runs a fsi::CoupledSolver in-process (unit tests).
//
// The schemes fill window, t0, t1, max_dt, iteration and implicit of the command; the rules a
// participant follows are those of fsi::serve (fsi/coupled_solver.hpp): save at iteration 0
// of an implicit window and restore before later iterations; t1 == t0 (the initial exchange,
// iteration 0, not implicit): do not step, record non-empty received data as the partner's
// value at t0 and send back the current interface data; otherwise advance from t0 to t1 in
// substeps of at most max_dt, treating the received data as the partner's value at t1.
#include <string>

#include "fsi/commands.hpp"
#include "fsi/interface_data.hpp"

namespace fsi::coupling {

class Participant {
 public:
  virtual ~Participant() = default;
  virtual std::string name() const = 0;
  // Split so that parallel schemes can let both participants compute at once: start both,
  // then finish both. `in` stays valid until finish_advance returns.
  virtual void start_advance(const fsi::AdvanceCommand& command, const fsi::InterfaceData& in) = 0;
  // The participant's Done: compute_seconds, substeps, suggested_dt (0 = no limit), metrics.
  virtual fsi::DoneReport finish_advance(fsi::InterfaceData& out) = 0;
};

}  // namespace fsi::coupling
