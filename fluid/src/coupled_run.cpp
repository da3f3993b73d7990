#include "fluid/coupled_run.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "fluid/checkpoint.hpp"
#include "fluid/coupled_traction.hpp"
#include "fluid/driver.hpp"
#include "fluid/field_output.hpp"
#include "fluid/run_config.hpp"
#include "fsi/bootstrap.hpp"
#include "fsi/config.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/join_run.hpp"
#include "fsi/participant.hpp"
#include "fsi/timer.hpp"

namespace fsi::fluid {

namespace {
namespace fs = std::filesystem;

class CoupledFluid {
 public:
  CoupledFluid(FluidDriver& driver, fsi::Participant& link, std::string name, fs::path out_dir)
      : driver_(driver),
        link_(link),
        name_(std::move(name)),
        out_dir_(std::move(out_dir)),
        sampler_(driver.grid(), driver.config().settings,
                 {driver.config().bc.periodic(0), driver.config().bc.periodic(1),
                  driver.config().bc.periodic(2)}) {}

  int serve() {
    for (;;) {
      const fsi::Command c = link_.next_command();
      fsi::DoneReport report;
      const double start = fsi::wall_seconds();
      switch (c.kind) {
        case fsi::CommandKind::Advance: {
          try {
            advance(c.advance, report);
          } catch (const fsi::BlowUpError& e) {
            link_.error(name_ + ": " + e.what(), fsi::ErrorKind::BlowUp);
            return 3;
          } catch (const fsi::UserError& e) {
            link_.error(name_ + ": " + e.what(), fsi::ErrorKind::User);
            return 1;
          }
          report.compute_seconds = fsi::wall_seconds() - start;
          link_.done(report, out_);
          break;
        }
        case fsi::CommandKind::Checkpoint:
        case fsi::CommandKind::Restore:
          try {  // a full disk or a damaged file: the coupler hears why (naming the file)
            if (c.kind == fsi::CommandKind::Checkpoint)
              write_checkpoint(fs::path(c.directory) / (name_ + ".h5"), driver_.state(), driver_.grid(),
                               driver_.comm());
            else
              driver_.prepare(fs::path(c.directory) / (name_ + ".h5"));
          } catch (const fsi::UserError& e) {
            link_.error(name_ + ": " + e.what(), fsi::ErrorKind::User);
            return 1;
          }
          link_.done(report);
          break;
        case fsi::CommandKind::Stop:
          stop_metrics(report);
          final_fields();
          link_.done(report);
          return 0;
      }
    }
  }

 private:
  void advance(const fsi::AdvanceCommand& a, fsi::DoneReport& report) {
    FluidState& s = driver_.state();
    if (a.must_save()) saved_ = s;  // same-size vectors: a copy, no allocation
    if (a.must_restore()) s = saved_;
    link_.receive(markers_);
    for (const auto& [key, value] : a.settings)  // schedule phases: none for the fluid yet
      throw fsi::UserError("fsi-fluid has no phase setting \"" + key + "\" (" + key + "=" + value +
                           ")");
    const double span = a.t1 - a.t0;
    if (std::abs(s.time - a.t0) > 1e-9 * std::max(1.0, std::abs(a.t0)) + 1e-12 * span)
      throw fsi::UserError("the fluid is at t = " + std::to_string(s.time) + " s but window " +
                           std::to_string(a.window) + " starts at t0 = " + std::to_string(a.t0) +
                           " s");
    // The step count is fixed at iteration 0, so every implicit iteration repeats the same steps.
    if (a.window != plan_window_ || a.iteration == 0) {
      double limit = driver_.next_dt();
      if (!(limit > 0.0)) limit = span;
      if (a.max_dt > 0.0) limit = std::min(limit, a.max_dt);
      plan_steps_ = span > 0.0 ? std::max<std::int64_t>(
                                     1, std::int64_t(std::ceil(span / limit * (1.0 - 1e-12))))
                               : 0;
      plan_window_ = a.window;
    }
    const double h = plan_steps_ > 0 ? span / double(plan_steps_) : 0.0;
    for (std::int64_t k = 0; k < plan_steps_; ++k) driver_.advance(h);
    s.time = a.t1;  // the window edge exactly (no drift from summing h)
    sample(a);
    steps_total_ += plan_steps_;
    t_now_ = a.t1;
    report.window = a.window;
    report.iteration = a.iteration;
    report.substeps = std::uint64_t(plan_steps_);
    report.suggested_dt = driver_.next_dt();
    report.metrics["max_divergence"] = driver_.diagnostics().max_divergence;
  }

  // Tractions at the markers inside this rank's block, in the order of send_fields.
  void sample(const fsi::AdvanceCommand& a) {
    if (out_.fields() != a.send_fields) out_.set_fields(a.send_fields);
    const std::size_t n = markers_.size();
    std::size_t owned = 0;
    const double* pos = nullptr;
    const double* nrm = nullptr;
    const double* area = nullptr;
    if (n > 0) {
      pos = markers_.field("position").data();
      nrm = markers_.field("normal").data();
      area = markers_.field("area").data();
      for (std::size_t h = 0; h < n; ++h)
        if (sampler_.owns({pos[3 * h], pos[3 * h + 1], pos[3 * h + 2]})) ++owned;
    }
    out_.resize(owned);
    out_.time = a.t1;
    const int ti = out_.field_index("traction");
    for (std::size_t f = 0; f < out_.fields().size(); ++f)
      if (int(f) != ti)
        throw fsi::UserError("fsi-fluid sends only \"traction:3\", not \"" + out_.fields()[f].name +
                             "\"");
    if (ti >= 0 && out_.fields()[std::size_t(ti)].components != 3)
      throw fsi::UserError("fsi-fluid sends traction with 3 components (\"traction:3\")");
    force_ = {0.0, 0.0, 0.0};
    std::size_t k = 0;
    for (std::size_t h = 0; h < n; ++h) {
      const std::array<double, 3> x{pos[3 * h], pos[3 * h + 1], pos[3 * h + 2]};
      if (!sampler_.owns(x)) continue;
      const auto t =
          sampler_.traction(driver_.state(), x, {nrm[3 * h], nrm[3 * h + 1], nrm[3 * h + 2]});
      out_.ids()[k] = markers_.ids()[h];
      if (ti >= 0) {
        auto tr = out_.field(std::size_t(ti));
        for (int c = 0; c < 3; ++c) tr[3 * k + std::size_t(c)] = t[std::size_t(c)];
      }
      for (int c = 0; c < 3; ++c) force_[std::size_t(c)] += t[std::size_t(c)] * area[h];
      ++k;
    }
    markers_last_ = n;
  }

  void stop_metrics(fsi::DoneReport& report) {
    std::array<double, 3> f{};
    MPI_Allreduce(force_.data(), f.data(), 3, MPI_DOUBLE, MPI_SUM, driver_.comm());
    const auto& d = driver_.diagnostics();
    report.metrics["force_x"] = f[0];
    report.metrics["force_y"] = f[1];
    report.metrics["force_z"] = f[2];
    report.metrics["markers"] = double(markers_last_);
    report.metrics["steps_total"] = double(steps_total_);
    report.metrics["t_final"] = t_now_;
    report.metrics["max_divergence"] = d.max_divergence;
    report.metrics["kinetic_energy"] = d.kinetic_energy;
    report.metrics["flow_rate"] = d.flow_rate;
    report.metrics["step_seconds"] = driver_.step_seconds();
  }

  // output.fields_every = 0 means "only at the end", as in a standalone run (the driver writes the
  // periodic snapshots itself).
  void final_fields() {
    if (driver_.config().fields_every > 0 || out_dir_.empty()) return;
    FieldOutput fields(driver_.grid(), driver_.comm(), out_dir_);
    fields.write(driver_.state());
  }

  FluidDriver& driver_;
  fsi::Participant& link_;
  std::string name_;
  fs::path out_dir_;
  TractionSampler sampler_;
  FluidState saved_;
  fsi::InterfaceData markers_, out_;
  std::uint64_t plan_window_ = ~0ull;
  std::int64_t plan_steps_ = 0, steps_total_ = 0;
  std::size_t markers_last_ = 0;
  double t_now_ = 0.0;
  std::array<double, 3> force_{};  // N, Σ t A over this rank's markers of the last window
};

}  // namespace

bool coupled_scene(const fsi::ProgramArgs& args) {
  try {
    return fsi::config::Scene::load(args.scene, args.overrides).has("coupling");
  } catch (const std::exception&) {
    return false;
  }
}

int coupled_main(const fsi::ProgramArgs& args) {
  auto scene = fsi::config::Scene::load(args.scene, args.overrides);
  // The coupler validated the top level; fsi-fluid checks its own sections.
  scene.validate(fluid_program_schema(), {"*"});
  RunConfig config = read_run_config(scene);
  if (args.check) {
    if (!args.resolved_file.empty()) fsi::write_file_atomic(args.resolved_file, scene.to_toml());
    return 0;
  }
  const std::string name = args.name.empty() ? "fluid" : args.name;
  // Checkpoints are the coupler's business (Checkpoint/Restore commands).
  config.checkpoint_every = 0;
  config.checkpoint_on_stop = false;
  int argc = 0;
  char** argv = nullptr;
  fsi::MpiSession mpi(argc, argv);
  try {
    auto link = fsi::join_coupled_run(args, scene, name, "fluid", {"implicit", "checkpoint", "adaptive-dt"});
    const fs::path out = fs::path(args.out_dir) / name;
    FluidDriver driver(config, link.comm(), out);
    driver.prepare();
    CoupledFluid fluid(driver, link, name, out);
    const int code = fluid.serve();
    if (link.rank() == 0 && code == 0)
      std::cout << "fsi-fluid: " << driver.state().step << " steps to t = " << driver.state().time
                << " s, " << driver.step_seconds() << " s in steps" << std::endl;
    return code;
  } catch (const fsi::PeerFailure& e) {
    fsi::exit_without_finalize("fsi-fluid " + name + ": peer failure: " + e.what(), 4);
  }
}

}  // namespace fsi::fluid
