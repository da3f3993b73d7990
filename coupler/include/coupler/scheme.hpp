#pragma once
// Coupling schemes (shared/DESIGN.md §3): serial-explicit, parallel-explicit, serial-implicit,
// parallel-implicit, chosen by name. "first" is the fluid-like participant (receives the
// second's data, e.g. positions, sends e.g. forces), "second" the solid-like one.
// - serial: first advances with the second's latest data, then second with first's new data.
// - parallel: both advance the same window at once from the other's latest data.
// - implicit: the window is repeated (participants restore their state) until the residual of
//   the accelerated data meets the convergence criteria. Serial accelerates the second's data,
//   parallel the data of both (scaled per field).
// The driver loops over windows itself (run_window) so it can checkpoint, switch phases and
// print progress in between.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "coupler/acceleration.hpp"
#include "coupler/convergence.hpp"
#include "coupler/interface_ops.hpp"
#include "coupler/scheme_participant.hpp"
#include "coupler/scheme_stats.hpp"

namespace fsi::coupling {

struct SchemeSettings {
  AccelerationSettings acceleration{};  // implicit schemes only
  ConvergenceCriteria convergence{};    // implicit schemes only
  // Implicit schemes: names of the exchanged fields that are iterated on (accelerated and
  // checked for convergence); the others (e.g. marker normals and areas) pass through with
  // their latest values. Empty = all fields. A name no participant sends is a UserError.
  std::vector<std::string> accelerated_fields{};
  // Implicit schemes: initial guess of a window's iteration. 0 = the last accepted values,
  // 1 = linear extrapolation from the last two windows (fewer iterations for smooth data).
  int extrapolation = 0;
  bool continue_unconverged = false;    // a window that reaches max_iterations unconverged:
                                        // false = throw ConvergenceError, true = accept, flag it
  double blowup_limit = 1e12;   // |interface value| above this is a blow-up (field's unit)
  double blowup_growth = 1e6;   // |value| above growth x the field's reference magnitude is a
                                // blow-up (0 = off). Reference: largest |value| of the initial
                                // exchange and of the first window in which the field is nonzero
                                // (so a run starting from rest with round-off-sized first values
                                // should set 0 here and rely on blowup_limit)
};

class CouplingScheme {
 public:
  virtual ~CouplingScheme() = default;
  CouplingScheme(const CouplingScheme&) = delete;
  CouplingScheme& operator=(const CouplingScheme&) = delete;

  virtual std::string name() const = 0;
  virtual bool implicit() const = 0;

  // Initial exchange by zero-length advances (second, first, second) so that each participant
  // knows the other's value at t_start. run_window calls it when not done yet; a scheme that
  // loaded or adopted an initialised state skips it.
  void initialize(double t_start);
  bool initialized() const { return initialized_; }

  // One coupling window [t0, t1]; max_dt_first/second = largest substep of each participant
  // (0 = one step per window). Throws fsi::BlowUpError on NaN/Inf or runaway interface values,
  // ConvergenceError when an implicit window does not converge (unless continue_unconverged).
  // A point set that changes (between windows, or between iterations) restarts the
  // acceleration: the new data are taken as they are (substitution) and iterated from there.
  WindowStats run_window(std::int64_t window, double t0, double t1, double max_dt_first,
                         double max_dt_second);

  // Convenience for tests: windows of size dt from t_start to t_end (the last one shortened to
  // end at t_end), each participant taking `substeps_*` equal substeps per full window.
  std::vector<WindowStats> run_to(double t_start, double t_end, double dt, int substeps_first = 1,
                                  int substeps_second = 1);

  // Interface values last sent by each participant (after the last accepted window).
  const InterfaceData& last_first() const { return last_first_; }
  const InterfaceData& last_second() const { return last_second_; }

  // Checkpoints: the scheme's whole state (last interface values, blow-up references,
  // acceleration history) as bytes; load restores it bitwise. Loading bytes saved by a scheme
  // of another name or acceleration is a UserError.
  std::string save() const;
  void load(const std::string& bytes);
  // Schedule phase switch: take the last interface values and blow-up references (not the
  // acceleration history) from the previous phase's scheme.
  void adopt_interface(const CouplingScheme& previous);

 protected:
  CouplingScheme(const SchemeSettings& settings, Participant& first, Participant& second);
  // Runs the window; on return last_first_/last_second_ hold the accepted values.
  virtual void advance(const fsi::AdvanceCommand& first_request, const fsi::AdvanceCommand& second_request,
                       WindowStats& stats) = 0;
  virtual std::string save_extra() const { return {}; }
  virtual void load_extra(const std::string&) {}

  enum class Sender { First, Second };
  // Blow-up reference of one field: the largest |value| seen until the end of the first window
  // in which it is nonzero (open until then). Plain words so that save() is bitwise stable.
  struct BlowupReference {
    double magnitude = 0.0;
    std::uint64_t open = 1;
  };

  // One call of a participant: finish adds its time and substeps to `stats` and checks the
  // data it sent for blow-up.
  void start(Participant& p, const fsi::AdvanceCommand& request, const InterfaceData& in);
  void finish(Participant& p, InterfaceData& out, ParticipantWindowStats& stats,
              const fsi::AdvanceCommand& request, Sender sender);
  void check_blowup(const InterfaceData& data, const std::string& sender_name,
                    const fsi::AdvanceCommand& request, Sender sender);

  SchemeSettings settings_;
  Participant& first_;
  Participant& second_;
  InterfaceData last_first_;   // data sent by first at the end of the last accepted window
  InterfaceData last_second_;  // data sent by second
  std::vector<BlowupReference> blowup_reference_first_;  // per field of first's data
  std::vector<BlowupReference> blowup_reference_second_;
  bool initialized_ = false;
};

// Valid scheme names: serial-explicit, parallel-explicit, serial-implicit, parallel-implicit.
const std::vector<std::string>& scheme_names();

// Throws fsi::UserError for an unknown scheme or acceleration name, naming the valid ones.
std::unique_ptr<CouplingScheme> make_scheme(const std::string& name, const SchemeSettings& settings,
                                            Participant& first, Participant& second);

}  // namespace fsi::coupling
