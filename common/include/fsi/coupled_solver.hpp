#pragma once
// What a solver implements to be a coupled participant; fsi::serve (serve.hpp) runs the command
// loop around it (docs/protocol.md §7). fsi-fluid, fsi-solid and fsi-oscillator implement it;
// they differ only in what the methods do.
//
//   class MySolver final : public fsi::CoupledSolver {
//     fsi::InterfaceData& incoming() override { return loads_; }      // filled before advance
//     double time() const override { return t_; }                       // windows start here
//     double stable_dt() const override { return dt_; }                 // substep limit, 0 = none
//     void save() override; void restore() override;                    // implicit iterations
//     void apply_setting(const std::string& k, const std::string& v) override;  // phases
//     void advance(const fsi::Window& w) override {                     // t0 -> t1
//       for (std::int64_t k = 0; k < w.substeps; ++k) step(w.dt);  t_ = w.command.t1; }
//     const fsi::InterfaceData& outgoing(const fsi::AdvanceCommand& a) override;  // this rank's part
//     void write_checkpoint(const std::filesystem::path& dir) override;   // DIR/<name>.*
//     void read_checkpoint(const std::filesystem::path& dir) override;
//     void finish(fsi::MetricMap& m) override;                          // Stop: outputs, metrics
//   };
//   return fsi::run_participant(args, scene, {"solid", "solid", {"implicit", "checkpoint"}},
//                               [&](fsi::Participant& link) { return std::make_unique<MySolver>(...); });
//
// serve() owns the rules every participant follows for an Advance [t0, t1] (in this order):
//  1. implicit windows: save() at iteration 0, restore() before every later iteration;
//  2. the incoming data into incoming(): the whole set on every rank (replicated), or, when
//     by_id(), each rank only the entries of owned_ids() in that order; an id the partner did
//     not send gets zeros (Window::received counts the ids that were sent);
//  3. the phase settings of the command (apply_setting per key; a UserError for unknown keys);
//  4. the window-start check: |time() - t0| <= 1e-9 max(1, |t0|) + 1e-12 (t1 - t0), else a
//     UserError (the solver and the coupler disagree about time);
//  5. the substep rule: k = max(1, ceil((t1 - t0) / limit (1 - 1e-12))) equal substeps, limit =
//     the smaller of stable_dt() and max_dt (either when the other is 0; t1 - t0 when both
//     are), chosen at iteration 0 and kept for the window's later iterations (so they repeat the same steps);
//  6. advance(), then outgoing() (fields in the order of AdvanceCommand::send_fields) goes back
//     with Done (substeps, suggested_window(), window_metrics()).
// Errors become the protocol's Error reply and the exit status (exit_status.hpp): BlowUpError
// -> blow-up, UserError -> user error, any other exception -> internal; a dead coupler ->
// dead peer. Messages are prefixed with the participant's name.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>

#include "fsi/commands.hpp"
#include "fsi/interface_data.hpp"

namespace fsi {

// One Advance as the solver sees it: the command and the substeps serve() chose for it.
struct Window {
  const AdvanceCommand& command;
  std::int64_t substeps = 0;  // equal substeps of dt; 0 when t1 == t0 (initial exchange)
  double dt = 0.0;            // s, (t1 - t0) / substeps
  double limit = 0.0;         // s, the step limit the count was chosen for
  std::size_t received = 0;   // points of incoming() that carry the partner's data
};

// Substeps of a window of `span` seconds (rule 5 above).
struct SubstepPlan {
  std::int64_t substeps = 0;
  double dt = 0.0;     // s
  double limit = 0.0;  // s
};
SubstepPlan plan_substeps(double span, double stable_dt, double max_dt);

using MetricMap = std::map<std::string, double>;

class CoupledSolver {
 public:
  virtual ~CoupledSolver() = default;

  // Incoming data: the buffer serve() fills before advance() (layout set by serve).
  virtual InterfaceData& incoming() = 0;
  // true: each rank takes only the entries of owned_ids() (e.g. the solid's markers by id);
  // false: every rank gets the whole set.
  virtual bool by_id() const { return false; }
  virtual std::span<const std::int64_t> owned_ids() { return {}; }

  virtual double time() const = 0;             // s, the solver's current time
  virtual double stable_dt() const { return 0.0; }  // s, own largest substep now; 0 = no limit
  virtual double suggested_window() const { return 0.0; }  // s, next window it can take; 0 = any

  // In-memory state for implicit windows (restore gives a bit-identical repeat).
  virtual void save() = 0;
  virtual void restore() = 0;
  // A schedule-phase setting (key without the participant's name); throws UserError for an
  // unknown key or value.
  virtual void apply_setting(const std::string& key, const std::string& value) = 0;

  // From command.t0 to command.t1 with incoming() (t1 == t0: record the data, do not step).
  virtual void advance(const Window& window) = 0;
  // This rank's outgoing part after advance(): fields exactly a.send_fields, in that order.
  virtual const InterfaceData& outgoing(const AdvanceCommand& a) = 0;
  // Metrics sent with every Done (Done.metrics), e.g. a divergence norm.
  virtual void window_metrics(MetricMap& metrics) { (void)metrics; }

  // Checkpoint / Restore commands: the solver's files in `dir` (collective).
  virtual void write_checkpoint(const std::filesystem::path& dir) = 0;
  virtual void read_checkpoint(const std::filesystem::path& dir) = 0;
  // Stop: final outputs and the run's metrics (they land in metrics.json as NAME.key).
  virtual void finish(MetricMap& metrics) = 0;
};

}  // namespace fsi
