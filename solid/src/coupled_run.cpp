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
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fsi/bootstrap.hpp"
#include "fsi/config.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/phase_settings.hpp"
#include "fsi/serve.hpp"
#include "fsi/program_args.hpp"
#include "fsi/solid/calibration.hpp"
#include "fsi/solid/checkpoint.hpp"
#include "fsi/solid/fragments.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/solid/markers.hpp"
#include "fsi/solid/medium_diagnostics.hpp"
#include "fsi/solid/model.hpp"
#include "fsi/solid/particle_output.hpp"
#include "fsi/solid/quasi_static.hpp"
#include "fsi/solid/schema.hpp"
#include "fsi/solid/solver.hpp"
#include "fsi/timer.hpp"
#include "fsi/window_metrics_log.hpp"

namespace fsi::solid {

namespace {
namespace fs = std::filesystem;

// The schedule-phase settings fsi-solid accepts (docs/protocol.md, Advance.settings): breaking =
// true|false, frozen = true|false, calibrate_exceedance = a probability in (0, 1), dynamics =
// dynamic|quasi-static. Throws UserError otherwise; used at run time and by --check.
void check_phase_setting(const std::string& key, const std::string& value) {
  if (key == "calibrate_exceedance") {
    char* end = nullptr;
    const double p = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !(p > 0.0 && p < 1.0))
      throw fsi::UserError("phase setting solid.calibrate_exceedance must be a probability in (0, 1), got \"" +
                           value + "\"");
    return;
  }
  if (key == "dynamics") {
    if (value != "dynamic" && value != "quasi-static")
      throw fsi::UserError("phase setting solid.dynamics must be dynamic or quasi-static, got \"" + value + "\"");
    return;
  }
  if (key != "breaking" && key != "frozen")
    throw fsi::UserError("fsi-solid knows the phase settings \"breaking\", \"frozen\" (true|false), "
                         "\"calibrate_exceedance\" (a probability) and \"dynamics\" (dynamic|quasi-static), not \"" +
                         key + "\"");
  if (value != "true" && value != "false")
    throw fsi::UserError("phase setting solid." + key + " must be true or false, got \"" + value + "\"");
}

// Whether a schedule phase of this participant sets solid.dynamics (the solver then builds both
// integrators at the start).
bool schedule_switches_dynamics(const fsi::config::Scene& scene, const std::string& name) {
  bool any = false;
  fsi::config::check_phase_settings(scene, name, [&](const std::string& key, const std::string&) {
    any = any || key == "dynamics";
  });
  return any;
}

class CoupledSolid final : public fsi::CoupledSolver {
 public:
  CoupledSolid(std::unique_ptr<SolidSolver> solver, MPI_Comm comm, std::string name, fs::path out, MediumBox box,
               long fields_every)
      : owned_solver_(std::move(solver)),
        solver_(*owned_solver_),
        m_(solver_.model()),
        comm_(comm),
        name_(std::move(name)),
        out_(std::move(out)),
        dt_own_(m_.dt),
        box_(box),
        alive_(std::size_t(m_.n_own), 1),
        fields_every_(fields_every) {
    MPI_Comm_rank(comm_, &rank_);
    int anchors = 0, any = 0;
    for (auto mo : m_.motion) anchors |= mo == Motion::Clamped || mo == Motion::Prescribed;
    MPI_Allreduce(&anchors, &any, 1, MPI_INT, MPI_MAX, comm_);
    anchored_ = any != 0;
    // A held body's clusters not connected to its anchors (loose spheres of a generated porous
    // medium) are removed at the start; quasi-static mode does this itself.
    if (anchored_ && !m_.params.quasi_static) cut_free_fragments(m_, label_, false);
    log_.emplace(out_ / "window_metrics.csv", rank_ == 0);
    MPI_Comm_size(comm_, &size_);
    solver_.markers();
  }

  // Tractions by marker id: each rank those of its own markers (zeros for a marker the fluid
  // did not see, e.g. new crack surface or the first window).
  fsi::InterfaceData& incoming() override { return loads_; }
  bool by_id() const override { return true; }
  std::span<const std::int64_t> owned_ids() override { return solver_.markers().id; }
  double time() const override { return m_.time; }
  // Quasi-static: no substep limit (one solve per window whatever its length).
  double stable_dt() const override { return m_.params.quasi_static ? 0.0 : dt_own_; }
  // suggested_window() = 0: the solid sub-cycles inside any window

  void save() override {
    solver_.save_state(saved_);
    impulse_saved_ = impulse_;
  }
  void restore() override {
    solver_.restore_state(saved_);
    impulse_ = impulse_saved_;
  }

  // Schedule-phase settings (docs/protocol.md, Advance.settings): breaking = true|false;
  // frozen = true|false (a rigid phase: the solid is not stepped and costs nothing; its markers
  // stay where they are); calibrate_exceedance = p (calibration.hpp: s0 from the current
  // stretches, once per run); dynamics = dynamic|quasi-static (the integrator from this window
  // on: e.g. quasi-static elastic windows, where one solve replaces ~10^3 substeps, and dynamic
  // fracture).
  void apply_setting(const std::string& key, const std::string& value) override {
    check_phase_setting(key, value);
    if (key == "calibrate_exceedance") return calibrate(key, value);
    if (key == "dynamics") return solver_.set_quasi_static(value == "quasi-static");
    if (key == "breaking") solver_.set_breaking(value == "true");
    else frozen_ = value == "true";
  }

  void advance(const fsi::Window& w) override {
    const fsi::AdvanceCommand& a = w.command;
    // output.fields_every: a particle snapshot of the accepted state after every N windows
    // (written when the next window starts, so implicit iterations never write one).
    if (fields_every_ > 0 && a.iteration == 0 && a.window > 0 && a.window % std::uint64_t(fields_every_) == 0 &&
        a.window != snapshot_window_) {
      snapshot_window_ = a.window;
      if (rank_ == 0) fs::create_directories(out_);
      MPI_Barrier(m_.comm);
      particle_output().write();
    }
    m_.time = a.t0;
    apply_loads(w.received);
    marker_updates_at_start_ = solver_.marker_updates();
    if (frozen_) {  // not stepped: at rest where it is, the window's loads recorded only
      m_.time = a.t1;
      bool moving = false;  // (only the first frozen window after a moving one has velocities)
      for (auto* v : {&m_.vx, &m_.vy, &m_.vz})
        moving = moving || std::any_of(v->begin(), v->end(), [](double x) { return x != 0.0; });
      if (moving) {
        for (auto* v : {&m_.vx, &m_.vy, &m_.vz}) std::fill(v->begin(), v->end(), 0.0);
        solver_.invalidate_markers();
      }
    } else if (m_.params.quasi_static) {  // one equilibrium solve per window (or none when skipped)
      substeps_total_ += solver_.advance(a.t1);
    } else {
      m_.dt = w.limit;  // the integrator takes w.substeps equal steps to t1 with this limit
      const std::uint64_t epoch_before = m_.bond_epoch;  // this rank's: bumped when it breaks bonds
      const long steps = solver_.advance(a.t1);
      m_.dt = dt_own_;
      // Fragments that bonds breaking cut free from the clamp are removed (eroded: counted,
      // no markers, not stepped) at the end of the window they detach in.
      if (anchored_) {
        int broke = m_.bond_epoch != epoch_before ? 1 : 0, any = 0;
        MPI_Allreduce(&broke, &any, 1, MPI_INT, MPI_MAX, m_.comm);
        if (any) cut_free_fragments(m_, label_, false);
      }
      if (a.t1 > a.t0 && steps != w.substeps)
        throw std::logic_error("fsi-solid took " + std::to_string(steps) + " substeps, the window rule " +
                               std::to_string(w.substeps));
      substeps_total_ += steps;
    }
    for (int c = 0; c < 3; ++c) impulse_[std::size_t(c)] += force_[std::size_t(c)] * (a.t1 - a.t0);
    // A rebuilt marker set (bonds broke) no longer matches the tractions stored per marker.
    const std::uint64_t epoch = solver_.markers().epoch;
    if (epoch != loads_epoch_) std::fill(traction_.begin(), traction_.end(), 0.0);
    traction_.resize(3 * solver_.markers().size());
    fill_markers(a);
  }
  const fsi::InterfaceData& outgoing(const fsi::AdvanceCommand&) override { return out_part_; }
  void window_metrics(fsi::MetricMap& metrics) override {
    medium_window_metrics(metrics);
    metrics["max_displacement"] = max_displacement();  // m, per window (deflection histories)
    // 1 when the markers sent at the end of this window were recomputed from a moved state, 0 when
    // reused: 0 while frozen (a rigid phase does no solid work). (A recomputation after a restart's
    // checkpoint read, at the window's start, does not count: the restarted rows stay bitwise.)
    metrics["markers_recomputed"] = solver_.marker_updates() > marker_updates_at_start_ ? 1.0 : 0.0;
    quasi_static_metrics(metrics, false);
    log_->row(m_.time, metrics);
  }

  void write_checkpoint(const fs::path& dir) override {
    fsi::solid::write_checkpoint(m_, dir / (name_ + ".bin"));
    write_impulse(dir / (name_ + "_impulse.txt"));
    if (calibration_ && rank_ == 0) {
      char text[160];
      std::snprintf(text, sizeof text, "%a %a %a %lld\n", calibration_->exceedance, calibration_->s0,
                    calibration_->fracture_energy, static_cast<long long>(calibration_->bonds));
      fsi::write_file_atomic(dir / (name_ + "_calibration.txt"), text);
    }
  }
  void read_checkpoint(const fs::path& dir) override {
    fsi::solid::read_checkpoint(m_, dir / (name_ + ".bin"));
    read_impulse(dir / (name_ + "_impulse.txt"));
    read_calibration(dir / (name_ + "_calibration.txt"));
    // RUN/checkpoints/<window>/ -> RUN/<name>/window_metrics.csv of the run restarted from
    log_->continue_from(dir.parent_path().parent_path() / name_ / "window_metrics.csv", m_.time);
    solver_.integrator().compute_forces();
    // Tractions are not checkpointed: zero until the first window after the restart (a restart
    // of a finished run writes its interface file with them).
    traction_.assign(3 * solver_.markers().size(), 0.0);
  }
  void finish(fsi::MetricMap& metrics) override { finish_impl(metrics); }

 private:
  // The received tractions (loads_, in the order of this rank's markers) -> F_h = t A_h / V_h
  // on the marker particles (by the solver).
  void apply_loads(std::size_t received) {
    const SurfaceMarkers& mk = solver_.markers();
    loads_epoch_ = mk.epoch;
    const std::size_t nm = mk.size();
    tx_.assign(nm, 0.0);  // capacity kept across windows
    ty_.assign(nm, 0.0);
    tz_.assign(nm, 0.0);
    traction_.resize(3 * nm);  // capacity kept across windows
    std::fill(traction_.begin(), traction_.end(), 0.0);
    loaded_ = received;
    force_ = {0.0, 0.0, 0.0};
    if (received > 0) {
      const int ti = loads_.field_index("traction");
      if (ti < 0 || loads_.fields()[std::size_t(ti)].components != 3)
        throw fsi::UserError("fsi-solid expects \"traction:3\" from its partner");
      const auto t = loads_.field(std::size_t(ti));
      if (t.size() != 3 * nm)  // the received set is the one sent last window: nothing may rebuild it before
        throw std::logic_error("fsi-solid: " + std::to_string(t.size() / 3) + " tractions received for " +
                               std::to_string(nm) + " markers (the marker set changed before the loads were applied)");
      for (std::size_t k = 0; k < nm; ++k) {
        for (int c = 0; c < 3; ++c) traction_[3 * k + std::size_t(c)] = t[3 * k + std::size_t(c)];
        tx_[k] = t[3 * k];
        ty_[k] = t[3 * k + 1];
        tz_[k] = t[3 * k + 2];
        for (int c = 0; c < 3; ++c) force_[std::size_t(c)] += t[3 * k + std::size_t(c)] * mk.area[k];
      }
    }
    solver_.set_marker_tractions(tx_, ty_, tz_);
  }

  void fill_markers(const fsi::AdvanceCommand& a) {
    const SurfaceMarkers& mk = solver_.markers();
    if (out_part_.fields() != a.send_fields) out_part_.set_fields(a.send_fields);
    const std::size_t n = mk.size();
    // Normals and areas follow the deformation (markers.hpp), but inside an implicit window they
    // keep the values of iteration 0: the coupler iterates on positions and velocities only, and
    // geometry that moved with every iteration would make the fixed point depend on fields the
    // acceleration does not see (IQN-ILS then stalls). A changed marker set sends fresh values.
    const bool reuse_geometry = a.implicit && a.iteration > 0 && geometry_window_ == a.window &&
                                out_part_.size() == n &&
                                std::equal(mk.id.begin(), mk.id.end(), out_part_.ids().begin());
    geometry_window_ = a.window;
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
        if (reuse_geometry) continue;  // keeps iteration 0's values (out_part_ is not cleared)
        src[0] = &mk.nx, src[1] = &mk.ny, src[2] = &mk.nz;
      } else if (spec.name == "area" && spec.components == 1) {
        if (!reuse_geometry) std::copy(mk.area.begin(), mk.area.end(), v.begin());
        continue;
      } else {
        throw fsi::UserError("fsi-solid sends position:3, velocity:3, normal:3 and area:1, not \"" +
                             spec.name + ":" + std::to_string(spec.components) + "\"");
      }
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < 3; ++c) v[3 * k + std::size_t(c)] = (*src[c])[k];
    }
  }

  void finish_impl(fsi::MetricMap& metrics) {
    // Force of the last window's tractions, max displacement, particles and the interface file.
    const SurfaceMarkers& mk = solver_.markers();
    const std::array<double, 4> local{force_[0], force_[1], force_[2], double(loaded_)};
    std::array<double, 4> sum{};
    MPI_Allreduce(local.data(), sum.data(), 4, MPI_DOUBLE, MPI_SUM, m_.comm);
    const double gmax = max_displacement();
    unsigned long long nm = mk.size(), gm = 0;
    MPI_Allreduce(&nm, &gm, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, m_.comm);
    metrics["force_x"] = sum[0];
    metrics["force_y"] = sum[1];
    metrics["force_z"] = sum[2];
    metrics["markers_loaded"] = sum[3];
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
      metrics["impulse_" + axis] = gpi[std::size_t(c)];
      metrics["momentum_" + axis] = gpi[std::size_t(c) + 3];
    }
    metrics["markers"] = double(gm);
    metrics["max_displacement"] = gmax;
    metrics["broken_bonds"] = double(m_.global_broken_bonds());
    metrics["substeps_total"] = double(substeps_total_);
    metrics["marker_updates"] = double(solver_.marker_updates());  // recomputations (none while frozen)
    metrics["t_final"] = m_.time;
    medium_window_metrics(metrics);
    quasi_static_metrics(metrics, true);
    if (calibration_) {
      metrics["calibration_exceedance"] = calibration_->exceedance;
      metrics["calibrated_s0"] = calibration_->s0;
      metrics["calibrated_fracture_energy"] = calibration_->fracture_energy;
    }
    if (rank_ == 0) fs::create_directories(out_);
    MPI_Barrier(m_.comm);
    particle_output().write();
    write_interface();
  }

  // Quasi-static solid (quasi_static.hpp): per window the bond passes, break rounds and final
  // relative residual of its solve (0 passes: skipped) and the mechanism particles treated in it;
  // at the end the totals. A solver with both integrators writes zeros in its dynamic windows.
  void quasi_static_metrics(fsi::MetricMap& metrics, bool at_end) const {
    const QuasiStatic* qs = solver_.quasi_static();
    if (!qs) return;
    const QuasiStatic::Stats& st = qs->stats();
    if (!at_end && !solver_.is_quasi_static()) {
      for (const char* key : {"mechanism_particles_window", "qs_passes", "qs_break_rounds", "qs_residual"})
        metrics[key] = 0.0;
      return;
    }
    if (!at_end) {  // (functions of the state: a restarted run writes the same rows)
      metrics["mechanism_particles_window"] = double(st.mechanism_particles_last);
      metrics["qs_passes"] = double(st.passes_last);
      metrics["qs_break_rounds"] = double(st.break_rounds_last);
      metrics["qs_residual"] = st.residual_last;
      return;
    }
    // Since this program started (a restarted run counts from its restart).
    metrics["mechanism_particles"] = double(st.mechanism_particles);
    metrics["mechanism_volume"] = st.mechanism_volume;  // m^3
    metrics["mechanism_particles_start"] = double(st.mechanism_particles_start);
    metrics["mechanism_under_constrained"] = double(st.mechanism_under_constrained);
    metrics["mechanism_ball_joints"] = double(st.mechanism_ball_joints);
    metrics["qs_solves"] = double(st.solves);
    metrics["qs_skipped"] = double(st.skipped);
    metrics["qs_passes_total"] = double(st.passes_total);
    metrics["qs_residual_max"] = st.residual_max;
    metrics["qs_break_cap_hits"] = double(st.break_cap_hits);
  }

  // Largest particle displacement |x − X0| over all ranks (m); collective.
  double max_displacement() const {
    double dmax = 0.0;
    for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i) {
      const double dx = m_.x[i] - m_.X0[i], dy = m_.y[i] - m_.Y0[i], dz = m_.z[i] - m_.Z0[i];
      dmax = std::max(dmax, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    double gmax = 0.0;
    MPI_Allreduce(&dmax, &gmax, 1, MPI_DOUBLE, MPI_MAX, m_.comm);
    return gmax;
  }

  // Porosity of the medium box, mean damage, broken bonds, force on the medium (Σ t A of the
  // window's tractions), the critical stretch in use; collective.
  void medium_window_metrics(fsi::MetricMap& metrics) const {
    std::array<double, 3> f{};
    MPI_Allreduce(force_.data(), f.data(), 3, MPI_DOUBLE, MPI_SUM, m_.comm);
    metrics["medium_force_x"] = f[0];
    metrics["medium_force_y"] = f[1];
    metrics["medium_force_z"] = f[2];
    metrics["critical_stretch"] = m_.material.s0;
    if (!box_.valid()) {
      metrics["broken_bonds"] = double(m_.global_broken_bonds());
      return;
    }
    // Eroded particles (fragments cut free from the clamp, quasi-static) are no longer medium.
    const auto no = std::size_t(m_.n_own);
    for (std::size_t i = 0; i < no; ++i) alive_[i] = m_.motion[i] != Motion::Eroded;
    const MediumMetrics mm = medium_metrics(m_, box_, &alive_);
    const std::int64_t removed = m_.global_eroded_particles();
    metrics["particles_removed"] = double(removed);
    metrics["removed_volume"] = double(removed) * m_.volume;  // m^3
    metrics["porosity"] = mm.porosity;
    metrics["particles_in_box"] = double(mm.particles_in_box);
    metrics["mean_damage"] = mm.mean_damage;
    metrics["broken_bonds"] = double(mm.broken_bonds);
  }

  // calibrate_exceedance: s0 at that exceedance of the current intact stretches, G0 from it;
  // written to OUT/<name>/calibration.json and the metrics. A run restarted after the
  // calibration keeps the checkpoint's s0 (the setting is sent again with a restart's window).
  void calibrate(const std::string& key, const std::string& value) {
    char* end = nullptr;
    const double p = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !(p > 0.0 && p < 1.0))
      throw fsi::UserError("phase setting solid." + key + " must be a probability in (0, 1), got \"" + value + "\"");
    if (calibration_) return;
    calibration_ = calibrate_critical_stretch(m_, p);
    if (rank_ == 0) fs::create_directories(out_);
    MPI_Barrier(m_.comm);
    particle_output().write();  // the deformed, unbroken state: the "before fracture" stresses
    if (rank_ != 0) return;
    char text[400];
    std::snprintf(text, sizeof text,
                  "{\n  \"time\": %.17g,\n  \"exceedance\": %.17g,\n  \"critical_stretch\": %.17g,\n"
                  "  \"fracture_energy\": %.17g,\n  \"intact_bonds\": %lld\n}\n",
                  m_.time, p, calibration_->s0, calibration_->fracture_energy,
                  static_cast<long long>(calibration_->bonds));
    fsi::write_file_atomic(out_ / "calibration.json", text);
    std::printf("fsi-solid: calibrated s0 = %.6g (%.3g%% of %lld intact bonds exceed it), G0 = %.6g J/m^2\n",
                calibration_->s0, 100.0 * p, static_cast<long long>(calibration_->bonds),
                calibration_->fracture_energy);
  }
  ParticleOutput& particle_output() {
    if (!particles_) particles_.emplace(m_, out_);
    return *particles_;
  }
  void read_calibration(const fs::path& file) {
    calibration_.reset();
    std::ifstream in(file);
    if (!in) return;  // not calibrated before the checkpoint
    std::string v[4];
    if (!(in >> v[0] >> v[1] >> v[2] >> v[3])) throw fsi::UserError("cannot read " + file.string());
    Calibration c;
    c.exceedance = std::strtod(v[0].c_str(), nullptr);
    c.s0 = std::strtod(v[1].c_str(), nullptr);
    c.fracture_energy = std::strtod(v[2].c_str(), nullptr);
    c.bonds = std::strtoll(v[3].c_str(), nullptr, 10);
    calibration_ = c;
    m_.material.s0 = c.s0;
  }

  // The accumulated coupling impulse of this rank (hex floats: exact) next to the checkpoint.
  void write_impulse(const fs::path& file) const {
    std::array<double, 3> all{};
    std::vector<double> parts(3 * std::size_t(size_));
    MPI_Gather(impulse_.data(), 3, MPI_DOUBLE, parts.data(), 3, MPI_DOUBLE, 0, m_.comm);
    if (rank_ != 0) return;
    for (int r = 0; r < size_; ++r)
      for (int c = 0; c < 3; ++c) all[std::size_t(c)] += parts[3 * std::size_t(r) + std::size_t(c)];
    char text[128];
    std::snprintf(text, sizeof text, "%a %a %a\n", all[0], all[1], all[2]);
    fsi::write_file_atomic(file, text);
  }
  // Restored impulse goes to rank 0 (only the sum over ranks is reported).
  void read_impulse(const fs::path& file) {
    impulse_ = {0.0, 0.0, 0.0};
    if (rank_ != 0) return;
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
    fsi::write_file_atomic(out_ / ("interface_r" + std::to_string(rank_) + ".csv"), f.str());
  }

  std::unique_ptr<SolidSolver> owned_solver_;
  SolidSolver& solver_;
  SolidModel& m_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::string name_;
  fs::path out_;
  double dt_own_;             // s, the model's own step (stable limit × safety, or the scene's)
  SolidSolver::State saved_;  // state at the start of an implicit window
  std::uint64_t loads_epoch_ = 0;  // marker-set epoch the stored tractions belong to
  std::uint64_t geometry_window_ = ~0ull;  // window whose normals/areas out_part_ holds
  fsi::InterfaceData loads_, out_part_;
  std::vector<double> tx_, ty_, tz_;      // Pa, traction per marker of this window
  std::vector<double> traction_;          // Pa, last received traction per marker (3 per marker)
  std::array<double, 3> force_{};         // N, Σ t A over the owned markers of the last window
  std::array<double, 3> impulse_{}, impulse_saved_{};  // N s, Σ over windows of force_ (t1 − t0)
  std::size_t loaded_ = 0;
  bool frozen_ = false;  // phase setting: not stepped
  long substeps_total_ = 0;
  long marker_updates_at_start_ = 0;  // solver_.marker_updates() after this window's loads were applied
  MediumBox box_;                            // the medium's original box (invalid: none)
  mutable std::vector<std::uint8_t> alive_;  // per own particle: not eroded (medium metrics)
  long fields_every_ = 0;                    // windows between particle snapshots (0 = end only)
  std::uint64_t snapshot_window_ = ~0ull;    // window whose start wrote the last snapshot
  bool anchored_ = false;                    // some particle is clamped or prescribed (all ranks)
  std::vector<double> label_;                // connectivity labels of cut_free_fragments (scratch)
  std::optional<Calibration> calibration_;   // once calibrate_exceedance ran (or restored)
  std::optional<fsi::WindowMetricsLog> log_;  // OUT/<name>/window_metrics.csv (rank 0)
  std::optional<ParticleOutput> particles_;   // snapshots: at the calibration and at Stop
};

int serve(const fsi::ProgramArgs& args) {
  auto scene = fsi::config::Scene::load(args.scene, args.overrides);
  scene.validate(fsi::config::common_schema(), {"*"});
  scene.validate(solid_schema(), {"*"});
  const SolidParams params = params_from_scene(scene);
  const MediumBox box = medium_box(scene, params.geometry);
  if (args.check) {
    int check_argc = 0;
    char** check_argv = nullptr;
    fsi::MpiSession check_mpi(check_argc, check_argv);
    SolidModel model(params, MPI_COMM_SELF);  // geometry and stable-limit checks, as standalone
    fsi::config::check_phase_settings(scene, args.name.empty() ? "solid" : args.name, check_phase_setting);
    if (!args.resolved_file.empty()) fsi::write_file_atomic(args.resolved_file, scene.to_toml());
    return 0;
  }
  const std::string name = args.name.empty() ? "solid" : args.name;
  return fsi::run_participant(args, scene, {name, "solid", {"implicit", "checkpoint", "by-id"}},
                              [&](fsi::Participant& link) {
                                const bool both = schedule_switches_dynamics(scene, name);
                                auto solver = std::make_unique<SolidSolver>(params, link.comm(), both);
                                if (link.rank() == 0) {
                                  std::cout << "fsi-solid: coupled, " << solver->model().lattice.size()
                                            << " particles, ";
                                  if (both)
                                    std::cout << "dynamic (dt = " << solver->dt()
                                              << " s) or quasi-static as the schedule's phases set";
                                  else if (params.quasi_static)
                                    std::cout << "quasi-static";
                                  else
                                    std::cout << "dt = " << solver->dt() << " s";
                                  std::cout << std::endl;
                                }
                                const SolidModel& model = solver->model();
                                std::int64_t mechanisms = 0;
                                if (const QuasiStatic* qs = solver->quasi_static()) {
                                  const QuasiStatic::Stats& st = qs->stats();
                                  mechanisms = st.mechanism_particles_start;
                                  if (link.rank() == 0 && mechanisms > 0)
                                    std::cout << "fsi-solid: quasi-static: " << mechanisms << " mechanism particles "
                                              << (params.qs.fragments == QuasiStaticParams::Fragments::Dynamic
                                                      ? "handed to dynamic stepping"
                                                      : "removed")
                                              << " at the start (" << st.mechanism_under_constrained
                                              << " under-constrained, " << st.mechanism_ball_joints
                                              << " beyond ball joints)" << std::endl;
                                  if (params.qs.fragments == QuasiStaticParams::Fragments::Dynamic) mechanisms = 0;
                                }
                                auto coupled = std::make_unique<CoupledSolid>(
                                    std::move(solver), link.comm(), name, fs::path(args.out_dir) / name, box,
                                    long(scene.table("output").integer("fields_every")));
                                const std::int64_t loose = model.global_eroded_particles() - mechanisms;
                                if (link.rank() == 0 && loose > 0)
                                  std::cout << "fsi-solid: " << loose
                                            << " particles not connected to a clamp removed at the start "
                                               "(loose material; counted in particles_removed)"
                                            << std::endl;
                                return coupled;
                              });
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
