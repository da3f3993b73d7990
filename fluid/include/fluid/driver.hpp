#pragma once
// fsi-fluid's driver: builds the solver from a RunConfig and runs a fluid-only scene (time loop,
// history.csv, field snapshots, checkpoints, blow-up guard). A coupled loop (later) calls
// prepare() once, then next_dt()/advance() per coupling window.
#include <mpi.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "fluid/decomposition.hpp"
#include "fluid/diagnostics.hpp"
#include "fluid/grid.hpp"
#include "fluid/run_config.hpp"
#include "fluid/state.hpp"
#include "fluid/step.hpp"
#include "fsi/output.hpp"

namespace fsi::fluid {

class FieldOutput;

Grid make_grid(const Decomposition& decomp, const std::array<double, 3>& length);

class FluidDriver {
 public:
  // out_dir empty: no files at all (tests, benchmarks).
  FluidDriver(const RunConfig& config, MPI_Comm comm, std::filesystem::path out_dir);
  ~FluidDriver();

  // Initial condition, or the state of a checkpoint (file or run directory).
  void prepare(const std::filesystem::path& restart = {});
  // The step the stability limits allow (adaptive) or the fixed one; throws UserError for a
  // fixed dt above the limit unless allowed.
  double next_dt() const;
  // One RK3 step, diagnostics, blow-up guard (throws BlowUpError), history row, outputs.
  void advance(double dt);
  // True at the end time / step count, or once steady (fluid.steady_tolerance).
  bool finished() const;
  // max|Δu|/Δt of the last step fell below fluid.steady_tolerance (> 0).
  bool steady() const;
  // prepare(), then advance() until the end, final fields and checkpoint. Returns steps taken.
  std::int64_t run(const std::filesystem::path& restart = {});

  FluidState& state() { return state_; }
  const FluidState& state() const { return state_; }
  const Grid& grid() const { return grid_; }
  const RunConfig& config() const { return config_; }
  const StepDiagnostics& diagnostics() const { return diag_; }
  Stepper& stepper() { return *stepper_; }
  const Decomposition& decomposition() const { return *decomp_; }
  MPI_Comm comm() const { return decomp_->cart(); }
  double step_seconds() const { return step_seconds_; }  // wall time inside Stepper::step
  // One line: wall time of run() split into momentum, Helmholtz, Poisson, halos and boundary
  // conditions, diagnostics, output and the rest (setup).
  std::string time_breakdown() const;
  // run() prints a progress line (rank 0, every output.progress_interval s); off for tests.
  void set_progress(bool on) { progress_ = on; }
  void write_checkpoint_now();

 private:
  void check_fixed_dt() const;
  void guard() const;
  void history_row(double dt);

  RunConfig config_;
  std::filesystem::path out_dir_;
  std::unique_ptr<Decomposition> decomp_;
  Grid grid_;
  std::unique_ptr<Stepper> stepper_;
  FluidState state_;
  StepDiagnostics diag_;
  std::unique_ptr<CsvWriter> history_;
  std::unique_ptr<FieldOutput> fields_;
  int rank_ = 0;
  double step_seconds_ = 0.0;
  double run_seconds_ = 0.0;
  fsi::Stopwatch diagnostics_time_, output_time_;
  bool progress_ = false;
  bool advanced_ = false;    // a step was taken since prepare() (max_du_dt is measured)
  double wall_speed_ = 0.0;  // m/s, |u|+|v|+|w| of the fastest moving wall
  Velocity previous_;        // velocity before the step (steady-state measure)
  std::filesystem::path last_checkpoint_;
  std::vector<double> row_ = std::vector<double>(8);  // history row, reused (no allocation per step)
};

}  // namespace fsi::fluid
