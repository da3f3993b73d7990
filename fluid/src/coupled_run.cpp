#include "fluid/coupled_run.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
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
#include "fsi/phase_settings.hpp"
#include "fsi/serve.hpp"

namespace fsi::fluid {

namespace {
namespace fs = std::filesystem;

// Schedule-phase settings (docs/protocol.md, Advance.settings): none for the fluid yet. Used at
// run time and by --check.
[[noreturn]] void check_phase_setting(const std::string& key, const std::string& value) {
  throw fsi::UserError("fsi-fluid has no phase setting \"" + key + "\" (" + key + "=" + value + ")");
}

class CoupledFluid final : public fsi::CoupledSolver {
 public:
  CoupledFluid(std::unique_ptr<FluidDriver> driver, std::string name, fs::path out_dir)
      : owned_driver_(std::move(driver)),
        driver_(*owned_driver_),
        name_(std::move(name)),
        out_dir_(std::move(out_dir)),
        sampler_(driver_.grid(), driver_.config().settings,
                 {driver_.config().bc.periodic(0), driver_.config().bc.periodic(1),
                  driver_.config().bc.periodic(2)}) {}

  fsi::InterfaceData& incoming() override { return markers_; }
  double time() const override { return driver_.state().time; }
  double stable_dt() const override { return driver_.next_dt(); }
  double suggested_window() const override { return driver_.next_dt(); }
  void save() override { saved_ = driver_.state(); }  // same-size vectors: a copy, no allocation
  void restore() override { driver_.state() = saved_; }
  void apply_setting(const std::string& key, const std::string& value) override {
    check_phase_setting(key, value);
  }

  void advance(const fsi::Window& w) override {
    for (std::int64_t k = 0; k < w.substeps; ++k) driver_.advance(w.dt);
    driver_.state().time = w.command.t1;  // the window edge exactly (no drift from summing dt)
    sample(w.command);
    steps_total_ += w.substeps;
    t_now_ = w.command.t1;
  }
  const fsi::InterfaceData& outgoing(const fsi::AdvanceCommand&) override { return out_; }
  void window_metrics(fsi::MetricMap& m) override { m["max_divergence"] = driver_.diagnostics().max_divergence; }

  void write_checkpoint(const fs::path& dir) override {
    fsi::fluid::write_checkpoint(dir / (name_ + ".h5"), driver_.state(), driver_.grid(), driver_.comm());
  }
  void read_checkpoint(const fs::path& dir) override { driver_.prepare(dir / (name_ + ".h5")); }
  void finish(fsi::MetricMap& m) override {
    stop_metrics(m);
    final_fields();
    int rank = 0;
    MPI_Comm_rank(driver_.comm(), &rank);
    if (rank == 0)
      std::cout << "fsi-fluid: " << driver_.state().step << " steps to t = " << driver_.state().time
                << " s, " << driver_.step_seconds() << " s in steps" << std::endl;
  }

 private:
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

  void stop_metrics(fsi::MetricMap& metrics) {
    std::array<double, 3> f{};
    MPI_Allreduce(force_.data(), f.data(), 3, MPI_DOUBLE, MPI_SUM, driver_.comm());
    const auto& d = driver_.diagnostics();
    metrics["force_x"] = f[0];
    metrics["force_y"] = f[1];
    metrics["force_z"] = f[2];
    metrics["markers"] = double(markers_last_);
    metrics["steps_total"] = double(steps_total_);
    metrics["t_final"] = t_now_;
    metrics["max_divergence"] = d.max_divergence;
    metrics["kinetic_energy"] = d.kinetic_energy;
    metrics["flow_rate"] = d.flow_rate;
    metrics["step_seconds"] = driver_.step_seconds();
  }

  // output.fields_every = 0 means "only at the end", as in a standalone run (the driver writes the
  // periodic snapshots itself).
  void final_fields() {
    if (driver_.config().fields_every > 0 || out_dir_.empty()) return;
    FieldOutput fields(driver_.grid(), driver_.comm(), out_dir_);
    fields.write(driver_.state());
  }

  std::unique_ptr<FluidDriver> owned_driver_;
  FluidDriver& driver_;
  std::string name_;
  fs::path out_dir_;
  TractionSampler sampler_;
  FluidState saved_;
  fsi::InterfaceData markers_, out_;
  std::int64_t steps_total_ = 0;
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
    fsi::config::check_phase_settings(scene, args.name.empty() ? "fluid" : args.name, check_phase_setting);
    if (!args.resolved_file.empty()) fsi::write_file_atomic(args.resolved_file, scene.to_toml());
    return 0;
  }
  const std::string name = args.name.empty() ? "fluid" : args.name;
  // Checkpoints are the coupler's business (Checkpoint/Restore commands).
  config.checkpoint_every = 0;
  config.checkpoint_on_stop = false;
  const fs::path out = fs::path(args.out_dir) / name;
  return fsi::run_participant(args, scene, {name, "fluid", {"implicit", "checkpoint", "adaptive-dt"}},
                              [&](fsi::Participant& link) {
                                auto driver = std::make_unique<FluidDriver>(config, link.comm(), out);
                                driver->prepare();
                                return std::make_unique<CoupledFluid>(std::move(driver), name, out);
                              });
}

}  // namespace fsi::fluid
