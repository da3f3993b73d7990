#pragma once
// The coupler's view of one participant, independent of transport (shared/DESIGN.md §3).
// The network-backed implementation is an adapter around the transport's PeerLink; the unit
// tests use in-process participants (oscillator/).
#include <cstdint>
#include <string>

#include "coupler/scheme_interface_data.hpp"

namespace fsi::coupling {

// One Advance command.
// Rules every participant follows:
// - t1 > t0: advance from t0 to t1 in substeps of at most max_dt (k = ceil((t1-t0)/max_dt)
//   equal substeps), treating the received data as the partner's value at t1 and the data
//   received last in the previous window (or at initialisation) as its value at t0, linearly
//   interpolated in between. Send back the interface data at t1.
// - implicit: at iteration 0 save the state (including the partner's value at t0); before each
//   iteration > 0 restore it. The first iteration 0 of a new window means the previous window
//   was accepted.
// - t1 == t0 (initialisation, iteration 0, implicit false): do not step; record non-empty
//   received data as the partner's value at t0 and send back the current interface data.
struct WindowRequest {
  std::int64_t window = 0;  // window index, 0-based
  double t0 = 0.0;          // window start
  double t1 = 0.0;          // window end
  double max_dt = 0.0;      // largest substep the participant may take (<= t1 - t0); 0 = t1 - t0
  int iteration = 0;        // 0-based iteration within the window
  bool implicit = false;    // the window may be repeated (save at iteration 0, restore after)
};

// What a participant reports with its outgoing data (protocol message Done).
struct WindowResult {
  double compute_seconds = 0.0;  // time the participant spent computing this request
  std::int64_t substeps = 0;     // substeps taken in this request
  double suggested_dt = 0.0;     // largest window it can take next; 0 = no limit
};

class Participant {
 public:
  virtual ~Participant() = default;
  virtual std::string name() const = 0;
  // Split so that parallel schemes can let both participants compute at once: start both,
  // then finish both. `in` stays valid until finish_advance returns.
  virtual void start_advance(const WindowRequest& request, const InterfaceData& in) = 0;
  virtual WindowResult finish_advance(InterfaceData& out) = 0;
};

}  // namespace fsi::coupling
