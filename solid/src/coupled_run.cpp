#include "fsi/solid/coupled_run.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "fsi/bootstrap.hpp"
#include "fsi/config.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/join_run.hpp"
#include "fsi/participant.hpp"
#include "fsi/program_args.hpp"
#include "fsi/solid/checkpoint.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/solid/markers.hpp"
#include "fsi/solid/model.hpp"
#include "fsi/solid/particle_output.hpp"
#include "fsi/solid/schema.hpp"
#include "fsi/solid/solver.hpp"
#include "fsi/timer.hpp"

namespace fsi::solid {

namespace {
namespace fs = std::filesystem;

class CoupledSolid {
 public:
  CoupledSolid(SolidSolver& solver, fsi::Participant& link, std::string name, fs::path out)
      : solver_(solver),
        m_(solver.model()),
        link_(link),
        name_(std::move(name)),
        out_(std::move(out)),
        dt_own_(m_.dt) {
    solver_.markers();
  }

  int serve() {
    for (;;) {
      const fsi::Command c = link_.next_command();
      fsi::DoneReport report;
      const double start = fsi::wall_seconds();
      switch (c.kind) {
        case fsi::CommandKind::Advance:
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
          link_.done(report, out_part_);
          break;
        case fsi::CommandKind::Checkpoint:
        case fsi::CommandKind::Restore:
          try {  // a full disk or a damaged file: the coupler hears why (naming the file)
            if (c.kind == fsi::CommandKind::Checkpoint) {
              write_checkpoint(m_, fs::path(c.directory) / (name_ + ".bin"));
              write_impulse(fs::path(c.directory) / (name_ + "_impulse.txt"));
            } else {
              read_checkpoint(m_, fs::path(c.directory) / (name_ + ".bin"));
              read_impulse(fs::path(c.directory) / (name_ + "_impulse.txt"));
              solver_.integrator().compute_forces();
              solver_.markers();
            }
          } catch (const fsi::UserError& e) {
            link_.error(name_ + ": " + e.what(), fsi::ErrorKind::User);
            return 1;
          }
          link_.done(report);
          break;
        case fsi::CommandKind::Stop:
          finish(report);
          link_.done(report);
          return 0;
      }
    }
  }

 private:
  void advance(const fsi::AdvanceCommand& a, fsi::DoneReport& report) {
    if (a.must_save()) {
      solver_.save_state(saved_);
      impulse_saved_ = impulse_;
    }
    if (a.must_restore()) {
      solver_.restore_state(saved_);
      impulse_ = impulse_saved_;
    }
    link_.receive(loads_);
    apply_settings(a);
    if (std::abs(m_.time - a.t0) > 1e-9 * std::max(1.0, std::abs(a.t0)))
      throw fsi::UserError("the solid is at t = " + std::to_string(m_.time) + " s but window " +
                           std::to_string(a.window) + " starts at t0 = " + std::to_string(a.t0) +
                           " s");
    m_.time = a.t0;
    apply_loads();
    m_.dt = a.max_dt > 0.0 ? std::min(dt_own_, a.max_dt) : dt_own_;
    const long steps = solver_.advance(a.t1);
    for (int c = 0; c < 3; ++c) impulse_[std::size_t(c)] += force_[std::size_t(c)] * (a.t1 - a.t0);
    m_.dt = dt_own_;
    substeps_total_ += steps;
    // A rebuilt marker set (bonds broke) no longer matches the tractions stored per marker.
    const std::uint64_t epoch = solver_.markers().epoch;
    if (epoch != loads_epoch_) std::fill(traction_.begin(), traction_.end(), 0.0);
    traction_.resize(3 * solver_.markers().size());
    fill_markers(a);
    report.window = a.window;
    report.iteration = a.iteration;
    report.substeps = std::uint64_t(steps);
    report.suggested_dt = 0.0;  // the solid sub-cycles inside any window
  }

  // Schedule-phase settings (docs/protocol.md, Advance.settings): breaking = true|false.
  void apply_settings(const fsi::AdvanceCommand& a) {
    for (const auto& [key, value] : a.settings) {
      if (key != "breaking")
        throw fsi::UserError("fsi-solid knows the phase setting \"breaking\" (true|false), not \"" +
                             key + "\"");
      if (value != "true" && value != "false")
        throw fsi::UserError("phase setting solid.breaking must be true or false, got \"" + value +
                             "\"");
      solver_.set_breaking(value == "true");
    }
  }

  // Tractions by id onto this rank's markers (none for a marker the fluid did not see); the
  // solver turns them into F_h = t A_h / V_h on the marker particles.
  void apply_loads() {
    const SurfaceMarkers& mk = solver_.markers();
    loads_epoch_ = mk.epoch;
    const std::size_t nm = mk.size();
    tx_.assign(nm, 0.0);  // capacity kept across windows
    ty_.assign(nm, 0.0);
    tz_.assign(nm, 0.0);
    traction_.resize(3 * nm);  // capacity kept across windows
    std::fill(traction_.begin(), traction_.end(), 0.0);
    loaded_ = 0;
    force_ = {0.0, 0.0, 0.0};
    if (loads_.size() > 0) {
      const auto t = loads_.field("traction");
      if (loads_.fields()[std::size_t(loads_.field_index("traction"))].components != 3)
        throw fsi::UserError("fsi-solid expects \"traction:3\" from its partner");
      // Where each marker's entry sits in the incoming set: looked up again only when the
      // incoming ids or the marker set changed (no hashing, no allocation in steady windows).
      const auto ids = loads_.ids();
      if (mk.epoch != lookup_epoch_ ||
          !std::equal(ids.begin(), ids.end(), lookup_ids_.begin(), lookup_ids_.end())) {
        index_.rebuild(ids);
        lookup_ids_.assign(ids.begin(), ids.end());
        lookup_.resize(nm);
        for (std::size_t k = 0; k < nm; ++k) lookup_[k] = index_.find(mk.id[k]);
        lookup_epoch_ = mk.epoch;
      }
      for (std::size_t k = 0; k < nm; ++k) {
        const std::ptrdiff_t pos = lookup_[k];
        if (pos < 0) continue;
        const auto p = std::size_t(pos);
        for (int c = 0; c < 3; ++c) traction_[3 * k + std::size_t(c)] = t[3 * p + std::size_t(c)];
        tx_[k] = t[3 * p];
        ty_[k] = t[3 * p + 1];
        tz_[k] = t[3 * p + 2];
        for (int c = 0; c < 3; ++c)
          force_[std::size_t(c)] += t[3 * p + std::size_t(c)] * mk.area[k];
        ++loaded_;
      }
    }
    solver_.set_marker_tractions(tx_, ty_, tz_);
  }

  void fill_markers(const fsi::AdvanceCommand& a) {
    const SurfaceMarkers& mk = solver_.markers();
    if (out_part_.fields() != a.send_fields) out_part_.set_fields(a.send_fields);
    const std::size_t n = mk.size();
    out_part_.resize(n);
    out_part_.time = a.t1;
    std::copy(mk.id.begin(), mk.id.end(), out_part_.ids().begin());
    for (std::size_t f = 0; f < out_part_.fields().size(); ++f) {
      const auto& spec = out_part_.fields()[f];
      auto v = out_part_.field(f);
      const std::vector<double>* src[3] = {nullptr, nullptr, nullptr};
      if (spec.name == "position" && spec.components == 3) {
        src[0] = &mk.x, src[1] = &mk.y, src[2] = &mk.z;
      } else if (spec.name == "velocity" && spec.components == 3) {
        src[0] = &mk.vx, src[1] = &mk.vy, src[2] = &mk.vz;
      } else if (spec.name == "normal" && spec.components == 3) {
        src[0] = &mk.nx, src[1] = &mk.ny, src[2] = &mk.nz;
      } else if (spec.name == "area" && spec.components == 1) {
        std::copy(mk.area.begin(), mk.area.end(), v.begin());
        continue;
      } else {
        throw fsi::UserError("fsi-solid sends position:3, velocity:3, normal:3 and area:1, not \"" +
                             spec.name + ":" + std::to_string(spec.components) + "\"");
      }
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < 3; ++c) v[3 * k + std::size_t(c)] = (*src[c])[k];
    }
  }

  void finish(fsi::DoneReport& report) {
    // Force of the last window's tractions, max displacement, particles and the interface file.
    const SurfaceMarkers& mk = solver_.markers();
    const std::array<double, 4> local{force_[0], force_[1], force_[2], double(loaded_)};
    std::array<double, 4> sum{};
    MPI_Allreduce(local.data(), sum.data(), 4, MPI_DOUBLE, MPI_SUM, m_.comm);
    double dmax = 0.0;
    for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i) {
      const double dx = m_.x[i] - m_.X0[i], dy = m_.y[i] - m_.Y0[i], dz = m_.z[i] - m_.Z0[i];
      dmax = std::max(dmax, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    double gmax = 0.0;
    MPI_Allreduce(&dmax, &gmax, 1, MPI_DOUBLE, MPI_MAX, m_.comm);
    unsigned long long nm = mk.size(), gm = 0;
    MPI_Allreduce(&nm, &gm, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, m_.comm);
    report.metrics["force_x"] = sum[0];
    report.metrics["force_y"] = sum[1];
    report.metrics["force_z"] = sum[2];
    report.metrics["markers_loaded"] = sum[3];
    // Momentum balance: the coupling forces are the only external ones on free particles.
    std::array<double, 6> pi{impulse_[0], impulse_[1], impulse_[2], 0.0, 0.0, 0.0};
    const double mass = m_.material.density * m_.volume;
    for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i) {
      pi[3] += mass * m_.vx[i];
      pi[4] += mass * m_.vy[i];
      pi[5] += mass * m_.vz[i];
    }
    std::array<double, 6> gpi{};
    MPI_Allreduce(pi.data(), gpi.data(), 6, MPI_DOUBLE, MPI_SUM, m_.comm);
    for (int c = 0; c < 3; ++c) {
      const std::string axis(1, char('x' + c));
      report.metrics["impulse_" + axis] = gpi[std::size_t(c)];
      report.metrics["momentum_" + axis] = gpi[std::size_t(c) + 3];
    }
    report.metrics["markers"] = double(gm);
    report.metrics["max_displacement"] = gmax;
    report.metrics["broken_bonds"] = double(m_.global_broken_bonds());
    report.metrics["substeps_total"] = double(substeps_total_);
    report.metrics["t_final"] = m_.time;
    if (link_.rank() == 0) fs::create_directories(out_);
    MPI_Barrier(m_.comm);
    ParticleOutput output(m_, out_);
    output.write();
    write_interface();
  }

  // The accumulated coupling impulse of this rank (hex floats: exact) next to the checkpoint.
  void write_impulse(const fs::path& file) const {
    std::array<double, 3> all{};
    std::vector<double> parts(3 * std::size_t(link_.size()));
    MPI_Gather(impulse_.data(), 3, MPI_DOUBLE, parts.data(), 3, MPI_DOUBLE, 0, m_.comm);
    if (link_.rank() != 0) return;
    for (int r = 0; r < link_.size(); ++r)
      for (int c = 0; c < 3; ++c) all[std::size_t(c)] += parts[3 * std::size_t(r) + std::size_t(c)];
    char text[128];
    std::snprintf(text, sizeof text, "%a %a %a\n", all[0], all[1], all[2]);
    fsi::write_file_atomic(file, text);
  }
  // Restored impulse goes to rank 0 (only the sum over ranks is reported).
  void read_impulse(const fs::path& file) {
    impulse_ = {0.0, 0.0, 0.0};
    if (link_.rank() != 0) return;
    std::ifstream in(file);
    std::string v[3];
    if (!(in >> v[0] >> v[1] >> v[2])) throw fsi::UserError("cannot read " + file.string());
    for (int c = 0; c < 3; ++c) impulse_[std::size_t(c)] = std::strtod(v[c].c_str(), nullptr);
  }

  // One CSV per rank: the owned markers with the tractions they received in the last window.
  void write_interface() {
    const SurfaceMarkers& mk = solver_.markers();
    std::ostringstream f;  // written atomically and checked (a full disk names the file)
    f.precision(17);
    f << "id,x,y,z,nx,ny,nz,area,tx,ty,tz\n";
    for (std::size_t k = 0; k < mk.size(); ++k) {
      f << mk.id[k] << "," << mk.x[k] << "," << mk.y[k] << "," << mk.z[k] << "," << mk.nx[k] << ","
        << mk.ny[k] << "," << mk.nz[k] << "," << mk.area[k];
      for (int c = 0; c < 3; ++c) f << "," << traction_[3 * k + std::size_t(c)];
      f << "\n";
    }
    fsi::write_file_atomic(out_ / ("interface_r" + std::to_string(link_.rank()) + ".csv"), f.str());
  }

  SolidSolver& solver_;
  SolidModel& m_;
  fsi::Participant& link_;
  std::string name_;
  fs::path out_;
  double dt_own_;             // s, the model's own step (stable limit × safety, or the scene's)
  SolidSolver::State saved_;  // state at the start of an implicit window
  std::uint64_t loads_epoch_ = 0;  // marker-set epoch the stored tractions belong to
  fsi::InterfaceData loads_, out_part_;
  fsi::IdIndex index_;
  std::vector<std::int64_t> lookup_ids_;  // incoming ids the lookup was built for
  std::vector<std::ptrdiff_t> lookup_;    // per marker: position in the incoming set, or -1
  std::uint64_t lookup_epoch_ = 0;        // marker-set epoch of the lookup
  std::vector<double> tx_, ty_, tz_;      // Pa, traction per marker of this window
  std::vector<double> traction_;          // Pa, last received traction per marker (3 per marker)
  std::array<double, 3> force_{};         // N, Σ t A over the owned markers of the last window
  std::array<double, 3> impulse_{}, impulse_saved_{};  // N s, Σ over windows of force_ (t1 − t0)
  std::size_t loaded_ = 0;
  long substeps_total_ = 0;
};

int serve(const fsi::ProgramArgs& args) {
  auto scene = fsi::config::Scene::load(args.scene, args.overrides);
  scene.validate(fsi::config::common_schema(), {"*"});
  scene.validate(solid_schema(), {"*"});
  const SolidParams params = params_from_scene(scene);
  if (args.check) {
    if (!args.resolved_file.empty()) fsi::write_file_atomic(args.resolved_file, scene.to_toml());
    return 0;
  }
  const std::string name = args.name.empty() ? "solid" : args.name;
  int argc = 0;
  char** argv = nullptr;
  fsi::MpiSession mpi(argc, argv);
  try {
    auto link = fsi::join_coupled_run(args, scene, name, "solid", {"implicit", "checkpoint", "by-id"});
    SolidSolver solver(params, link.comm());
    CoupledSolid solid(solver, link, name, fs::path(args.out_dir) / name);
    if (link.rank() == 0)
      std::cout << "fsi-solid: coupled, " << solver.model().lattice.size()
                << " particles, dt = " << solver.dt() << " s" << std::endl;
    return solid.serve();
  } catch (const fsi::PeerFailure& e) {
    fsi::exit_without_finalize("fsi-solid " + name + ": peer failure: " + e.what(), 4);
  }
}

}  // namespace

bool coupled_launch(int argc, char** argv) {
  try {
    const fsi::ProgramArgs args = fsi::parse_program_args(argc, argv);
    return fsi::config::Scene::load(args.scene, args.overrides).has("coupling");
  } catch (const std::exception&) {
    return false;
  }
}

int coupled_main(int argc, char** argv) { return fsi::run_program(argc, argv, serve); }

}  // namespace fsi::solid
