#include "fsi/solid/solver.hpp"

#include <algorithm>

#include "fsi/error.hpp"
#include "fsi/solid/quasi_static.hpp"

namespace fsi::solid {

std::unique_ptr<Integrator> make_integrator(SolidModel& model) {
  if (model.params.quasi_static) return std::make_unique<QuasiStatic>(model);
  return std::make_unique<VelocityVerlet>(model);
}

SolidSolver::SolidSolver(SolidParams params, MPI_Comm comm, bool both_integrators)
    : model_(std::move(params), comm),
      fx_(std::size_t(model_.n_own), 0.0),
      fy_(std::size_t(model_.n_own), 0.0),
      fz_(std::size_t(model_.n_own), 0.0) {
  // The quasi-static one first: it removes mechanisms and loose clusters, and the Verlet forces
  // are then those of what is left.
  if (both_integrators || model_.params.quasi_static) quasi_static_ = std::make_unique<QuasiStatic>(model_);
  if (both_integrators || !model_.params.quasi_static) verlet_ = std::make_unique<VelocityVerlet>(model_);
  integrator_ = model_.params.quasi_static ? static_cast<Integrator*>(quasi_static_.get()) : verlet_.get();
}

SolidSolver::~SolidSolver() = default;

void SolidSolver::set_quasi_static(bool on) {
  if (on == model_.params.quasi_static) return;
  if (!(on ? static_cast<bool>(quasi_static_) : static_cast<bool>(verlet_)))
    throw UserError(std::string("solid: cannot switch to the ") + (on ? "quasi-static" : "dynamic") +
                    " integrator: this solver was built without it (a schedule phase setting "
                    "solid.dynamics builds both)");
  model_.params.quasi_static = on;
  markers_valid_ = false;
  if (on) {
    model_.solved = false;  // the solved load is an older phase's
    integrator_ = quasi_static_.get();
  } else {
    integrator_ = verlet_.get();
  }
  // The forces of the current state (Verlet's first half kick needs them), without breaking:
  // bonds break in the window's steps, as in a run that was dynamic all along (whose forces at a
  // window start come from the last step). Breaking here would change the marker set before the
  // window's tractions, received for the old set, are applied.
  const bool breaking = model_.params.breaking;
  model_.params.breaking = false;
  integrator_->compute_forces();
  model_.params.breaking = breaking;
}

long SolidSolver::advance(double t1, double max_dt) {
  const double own = model_.dt, limit = model_.dt_limit;
  if (max_dt > 0.0) model_.dt = std::min(own, max_dt);
  const long steps = integrator_->advance(t1);
  if (model_.dt_limit == limit) model_.dt = own;  // else refresh_stable_dt set the new own step
  return steps;
}

const SurfaceMarkers& SolidSolver::markers() {
  // Positions and velocities move only in a step (model_.step) or a restore / checkpoint read /
  // bond change (the bond epoch); anything else that edits them calls invalidate_markers().
  if (markers_valid_ && model_.step == markers_step_ && model_.bond_epoch == markers_.epoch && !model_.bonds_changed)
    return markers_;
  update_markers(model_, markers_);
  markers_step_ = model_.step;
  markers_valid_ = true;
  ++marker_updates_;
  return markers_;
}

void SolidSolver::set_marker_tractions(std::span<const double> tx, std::span<const double> ty,
                                       std::span<const double> tz) {
  const std::size_t n = markers_.size();
  if (tx.size() != n || ty.size() != n || tz.size() != n)
    throw UserError("solid: got tractions for " + std::to_string(tx.size()) + " markers, this rank has " +
                    std::to_string(n));
  std::fill(fx_.begin(), fx_.end(), 0.0);
  std::fill(fy_.begin(), fy_.end(), 0.0);
  std::fill(fz_.begin(), fz_.end(), 0.0);
  const double inv_volume = 1.0 / model_.volume;
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = std::size_t(markers_.particle[k]);
    const double a = markers_.area[k] * inv_volume;
    fx_[i] = tx[k] * a;
    fy_[i] = ty[k] * a;
    fz_[i] = tz[k] * a;
  }
  integrator_->set_external_force(fx_, fy_, fz_);
}

void SolidSolver::save_state(State& s) const {
  const auto n = std::ptrdiff_t(model_.n_own);
  s.x.assign(model_.x.begin(), model_.x.begin() + n);
  s.y.assign(model_.y.begin(), model_.y.begin() + n);
  s.z.assign(model_.z.begin(), model_.z.begin() + n);
  s.vx = model_.vx;
  s.vy = model_.vy;
  s.vz = model_.vz;
  s.w = model_.bonds.w;
  s.motion = model_.motion;
  s.marker_allowed = model_.marker_allowed;
  s.solved_ex = model_.solved_ex;
  s.solved_ey = model_.solved_ey;
  s.solved_ez = model_.solved_ez;
  s.solved = model_.solved;
  s.solved_broke_checked = model_.solved_broke_checked;
  s.time = model_.time;
  s.dt = model_.dt;
  s.dt_limit = model_.dt_limit;
  s.dt_break_level = model_.dt_break_level;
  s.step = model_.step;
  s.broken = model_.broken_bonds;
  s.fracture_energy = model_.fracture_energy_local;
}

void SolidSolver::restore_state(const State& s) {
  std::copy(s.x.begin(), s.x.end(), model_.x.begin());
  std::copy(s.y.begin(), s.y.end(), model_.y.begin());
  std::copy(s.z.begin(), s.z.end(), model_.z.begin());
  model_.vx = s.vx;
  model_.vy = s.vy;
  model_.vz = s.vz;
  model_.bonds.w = s.w;
  model_.motion = s.motion;
  model_.marker_allowed = s.marker_allowed;
  model_.solved_ex = s.solved_ex;
  model_.solved_ey = s.solved_ey;
  model_.solved_ez = s.solved_ez;
  model_.solved = s.solved;
  model_.solved_broke_checked = s.solved_broke_checked;
  model_.time = s.time;
  model_.dt = s.dt;
  model_.dt_limit = s.dt_limit;
  model_.dt_break_level = s.dt_break_level;
  model_.step = s.step;
  model_.broken_bonds = s.broken;
  model_.fracture_energy_local = s.fracture_energy;
  ++model_.bond_epoch;
  model_.contact.xb.clear();
  integrator_->compute_forces();  // same state -> the same forces, bit for bit
}

}  // namespace fsi::solid
