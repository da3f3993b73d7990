#include "fsi/solid/integrator.hpp"

#include <cmath>
#include <sstream>

#include "fsi/error.hpp"
#include "fsi/solid/bond_kernel.hpp"
#include "fsi/solid/contact.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

Integrator::Integrator(SolidModel& model) : m_(model) {
  for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i) {
    m_.ex[i] = m_.bx[i];
    m_.ey[i] = m_.by[i];
    m_.ez[i] = m_.bz[i];
  }
}

VelocityVerlet::VelocityVerlet(SolidModel& model) : Integrator(model) { compute_forces(); }

void Integrator::set_external_force(std::span<const double> fx, std::span<const double> fy,
                                        std::span<const double> fz) {
  if (fx.size() != std::size_t(m_.n_own) || fy.size() != fx.size() || fz.size() != fx.size())
    throw UserError("solid: external force arrays must have one entry per owned particle");
  for (std::size_t i = 0; i < fx.size(); ++i) {
    m_.ex[i] = m_.bx[i] + fx[i];
    m_.ey[i] = m_.by[i] + fy[i];
    m_.ez[i] = m_.bz[i] + fz[i];
  }
}

void VelocityVerlet::compute_forces() {
  if (m_.nranks == 1) {
    timers_.bonds.start();
    compute_bond_forces(m_);
    timers_.bonds.stop();
  } else {
    // One pass over the rows in order after the (small, shared-memory) ghost exchange: splitting
    // the rows into interior and boundary passes to overlap the exchange costs more in locality
    // than the exchange itself.
    timers_.exchange.start();
    m_.exchange_positions();
    timers_.exchange.stop();
    timers_.bonds.start();
    compute_bond_forces(m_);
    timers_.bonds.stop();
  }
  if (m_.params.contact) {
    timers_.contact.start();
    if (contact_needs_rebuild(m_)) build_contact_list(m_);
    add_contact_forces(m_);
    timers_.contact.stop();
  }
}

void VelocityVerlet::step(double h) {
  SolidModel& m = m_;
  const std::size_t n = std::size_t(m.n_own);
  const double inv_rho = 1.0 / m.material.density;
  const double hh = 0.5 * h;
  const double damp1 = 1.0 - m.params.damping * hh, damp2 = 1.0 / (1.0 + m.params.damping * hh);
  double* __restrict vx = m.vx.data();
  double* __restrict vy = m.vy.data();
  double* __restrict vz = m.vz.data();
  timers_.integrate.start();
  for (std::size_t i = 0; i < n; ++i) {
    switch (m.motion[i]) {
      case Motion::Free:
      case Motion::Fragment:  // (quasi-static mode only) moves like a free particle
        vx[i] = vx[i] * damp1 + hh * inv_rho * (m.fx[i] + m.ex[i]);
        vy[i] = vy[i] * damp1 + hh * inv_rho * (m.fy[i] + m.ey[i]);
        vz[i] = vz[i] * damp1 + hh * inv_rho * (m.fz[i] + m.ez[i]);
        break;
      case Motion::Clamped:
      case Motion::Eroded:
        vx[i] = vy[i] = vz[i] = 0.0;
        break;
      case Motion::Prescribed:
        vx[i] = m.pvx[i];
        vy[i] = m.pvy[i];
        vz[i] = m.pvz[i];
        break;
    }
    m.x[i] += h * vx[i];
    m.y[i] += h * vy[i];
    m.z[i] += h * vz[i];
  }
  timers_.integrate.stop();
  compute_forces();
  timers_.integrate.start();
  for (std::size_t i = 0; i < n; ++i) {
    if (m.motion[i] != Motion::Free && m.motion[i] != Motion::Fragment) continue;
    vx[i] = (vx[i] + hh * inv_rho * (m.fx[i] + m.ex[i])) * damp2;
    vy[i] = (vy[i] + hh * inv_rho * (m.fy[i] + m.ey[i])) * damp2;
    vz[i] = (vz[i] + hh * inv_rho * (m.fz[i] + m.ez[i])) * damp2;
  }
  timers_.integrate.stop();
  m.time += h;
  ++m.step;
  timers_.guard.start();
  local_guard();
  if (m.step % kGuardInterval == 0) check_blowup(h);
  timers_.guard.stop();
}

long VelocityVerlet::advance(double t1) {
  const double span = t1 - m_.time;
  if (span <= 0.0) return 0;
  const long k = long(std::ceil(span / m_.dt * (1.0 - 1e-12)));
  const long steps = std::max(k, 1L);
  const double h = span / double(steps);
  const double t0 = m_.time;
  for (long s = 1; s <= steps; ++s) {
    step(h);
    m_.time = t0 + double(s) * h;  // no drift of the window end
  }
  m_.time = t1;
  check_blowup(h);  // every window ends checked
  m_.refresh_stable_dt();
  return steps;
}

void VelocityVerlet::local_guard() {
  double vmax2 = 0.0;
  bool finite = true;
  for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i) {
    const double v2 = m_.vx[i] * m_.vx[i] + m_.vy[i] * m_.vy[i] + m_.vz[i] * m_.vz[i];
    finite &= std::isfinite(v2) && std::isfinite(m_.x[i] + m_.y[i] + m_.z[i]);
    vmax2 = std::max(vmax2, v2);
  }
  guard_vmax2_ = std::max(guard_vmax2_, vmax2);
  guard_finite_ = guard_finite_ && finite;
}

void VelocityVerlet::check_blowup(double h) {
  const double vmax2 = guard_vmax2_;
  const bool finite = guard_finite_;
  guard_vmax2_ = 0.0;
  guard_finite_ = true;
  const double lim = m_.params.blowup_velocity * m_.params.spacing / h;
  int bad = (!finite || vmax2 > lim * lim) ? 1 : 0, any = 0;
  MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, m_.comm);
  if (!any) return;
  std::ostringstream msg;
  msg << "solid blew up at step " << m_.step << " (t = " << m_.time << " s): ";
  if (bad && !finite)
    msg << "non-finite velocity or position";
  else if (bad)
    msg << "particle speed " << std::sqrt(vmax2) << " m/s moves more than " << m_.params.blowup_velocity
        << " lattice spacings per step (runaway kinetic energy)";
  else
    msg << "detected on another rank";
  msg << "; dt = " << h << " s, stable limit " << m_.dt_limit
      << " s. Lower solid.dt / dt_safety or check the loads.";
  throw BlowUpError(msg.str());
}

}  // namespace fsi::solid
