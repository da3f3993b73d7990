// The participant command loop (serve.hpp) and the per-Advance rules (coupled_solver.hpp).
#include "fsi/serve.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "fsi/bootstrap.hpp"
#include "fsi/error.hpp"
#include "fsi/exit_status.hpp"
#include "fsi/join_run.hpp"
#include "fsi/timer.hpp"

namespace fsi {

namespace {
std::string seconds(double t) {
  std::ostringstream s;
  s.precision(12);
  s << t;
  return s.str();
}

// The word run_program (program_args.cpp) prints for an exit status: the launcher reads the
// status back from it when mpirun loses it (tools/fsi_launch.py, STATUS_OF_KIND).
const char* status_word(int status) {
  switch (static_cast<ExitStatus>(status)) {
    case ExitStatus::BlowUp: return "blow-up";
    case ExitStatus::DeadPeer: return "peer failure";
    case ExitStatus::Internal: return "internal error";
    default: return "error";
  }
}
}  // namespace

SubstepPlan plan_substeps(double span, double stable_dt, double max_dt) {
  if (!(span > 0.0)) return {};
  double limit = stable_dt > 0.0 ? stable_dt : span;
  if (max_dt > 0.0) limit = std::min(limit, max_dt);
  // a relative slack of 1e-12 absorbs round-off in span / limit
  const auto k = std::max<std::int64_t>(1, std::int64_t(std::ceil(span / limit * (1.0 - 1e-12))));
  return {k, span / double(k), limit};
}

AdvanceRules::AdvanceRules(CoupledSolver& solver, std::string name)
    : solver_(solver), name_(std::move(name)) {}

void AdvanceRules::begin(const AdvanceCommand& a) {
  if (a.iteration > 0 && !a.implicit)
    throw UserError("iteration " + std::to_string(a.iteration) + " of window " +
                    std::to_string(a.window) + ", which is not implicit");
  if (a.must_save()) {
    solver_.save();
    saved_window_ = a.window;
  }
  if (a.must_restore()) {
    if (saved_window_ != a.window)
      throw UserError("iteration " + std::to_string(a.iteration) + " of window " +
                      std::to_string(a.window) +
                      " without iteration 0 of an implicit window before it");
    solver_.restore();
  }
}

void AdvanceRules::run(const AdvanceCommand& a, std::size_t received, DoneReport& report) {
  for (const auto& [key, value] : a.settings) solver_.apply_setting(key, value);
  const double span = a.t1 - a.t0;
  if (!(span >= 0.0))
    throw UserError("window " + std::to_string(a.window) + " ends at t1 = " + seconds(a.t1) +
                    " s before it starts (t0 = " + seconds(a.t0) + " s)");
  const double t = solver_.time();
  if (std::abs(t - a.t0) > 1e-9 * std::max(1.0, std::abs(a.t0)) + 1e-12 * span)
    throw UserError(name_ + " is at t = " + seconds(t) + " s but window " +
                    std::to_string(a.window) + " starts at t0 = " + seconds(a.t0) + " s");
  // The step count is fixed at iteration 0, so every implicit iteration repeats the same steps.
  if (a.window != plan_window_ || a.iteration == 0) {
    plan_ = plan_substeps(span, solver_.stable_dt(), a.max_dt);
    plan_window_ = a.window;
  }
  solver_.advance(Window{a, plan_.substeps, plan_.dt, plan_.limit, received});
  report.window = a.window;
  report.iteration = a.iteration;
  report.substeps = std::uint64_t(plan_.substeps);
  report.suggested_dt = solver_.suggested_window();
  solver_.window_metrics(report.metrics);
}

int serve(Participant& link, CoupledSolver& solver, const std::string& name, std::string* error) {
  AdvanceRules rules(solver, name);
  const auto failed = [&](const std::string& message, ErrorKind kind, ExitStatus status, CommandKind command) {
    link.error(message, kind);
    if (error) *error = message;
    // a failed Checkpoint/Restore: the coupler gives up without stopping the others, so MPI_Finalize
    // would wait for them; the caller ends the process (run_participant: exit_without_finalize)
    if (command != CommandKind::Advance) throw ServeAbort(message, status);
    return exit_code(status);
  };
  for (;;) {
    const Command c = link.next_command();  // PeerFailure: to the caller
    const double start = wall_seconds();
    DoneReport report;
    try {
      switch (c.kind) {
        case CommandKind::Advance: {
          const AdvanceCommand& a = c.advance;
          rules.begin(a);
          std::size_t received = 0;
          if (solver.by_id())
            received = link.receive_owned(solver.owned_ids(), solver.incoming(), MissingIds::Zero);
          else {
            link.receive(solver.incoming());
            received = solver.incoming().size();
          }
          rules.run(a, received, report);
          report.compute_seconds = wall_seconds() - start;
          link.done(report, solver.outgoing(a));
          break;
        }
        // Done only when every rank is through with its files (rank 0 answers alone): the coupler
        // then writes the manifest and renames the checkpoint directory, or may delete old ones
        case CommandKind::Checkpoint:
          solver.write_checkpoint(c.directory);
          MPI_Barrier(link.comm());
          link.done(report);
          break;
        case CommandKind::Restore:
          solver.read_checkpoint(c.directory);
          MPI_Barrier(link.comm());
          link.done(report);
          break;
        case CommandKind::Stop:
          solver.finish(report.metrics);
          link.done(report);
          return exit_code(ExitStatus::Ok);
      }
    } catch (const PeerFailure&) {
      throw;
    } catch (const BlowUpError& e) {
      return failed(name + ": " + e.what(), ErrorKind::BlowUp, ExitStatus::BlowUp, c.kind);
    } catch (const UserError& e) {
      return failed(name + ": " + e.what(), ErrorKind::User, ExitStatus::UserError, c.kind);
    } catch (const std::exception& e) {
      return failed(name + ": internal error: " + e.what(), ErrorKind::Internal, ExitStatus::Internal, c.kind);
    }
  }
}

int run_participant(const ProgramArgs& args, const config::Scene& scene, const ParticipantSpec& spec,
                    const SolverFactory& make_solver) {
  int argc = 0;
  char** argv = nullptr;
  MpiSession mpi(argc, argv);
  try {
    Participant link = join_coupled_run(args, scene, spec.name, spec.role, spec.capabilities);
    std::unique_ptr<CoupledSolver> solver = make_solver(link);
    std::string error;
    const int status = serve(link, *solver, spec.name, &error);
    // MPI_Finalize (the session's destructor) waits for every program of an MPMD job: say why first
    if (status != exit_code(ExitStatus::Ok)) {
      std::fflush(stdout);
      std::fprintf(stderr, "%s: %s: %s\n", args.program.c_str(), status_word(status), error.c_str());
      std::fflush(stderr);
    }
    return status;
  } catch (const PeerFailure& e) {
    exit_without_finalize(args.program + " " + spec.name + ": peer failure: " + e.what(),
                          exit_code(ExitStatus::DeadPeer));
  } catch (const ServeAbort& e) {
    exit_without_finalize(args.program + ": " + status_word(exit_code(e.status)) + ": " + e.what(),
                          exit_code(e.status));
  } catch (const UserError& e) {
    exit_without_finalize(args.program + ": error: " + e.what(), exit_code(ExitStatus::UserError));
  }
}

}  // namespace fsi
