// One oscillator mass: Newmark average acceleration (trapezoid) with the partner's value
// linearly interpolated over the window, k substeps (see mass.hpp).
#include "oscillator/mass.hpp"

#include <array>
#include <cmath>
#include <cstring>

#include "fsi/error.hpp"

namespace fsi::oscillator {

OscillatorMass::OscillatorMass(const coupling::OscillatorParams& params, int which)
    : p_(params), which_(which) {
  if (which != 1 && which != 2)
    throw UserError("oscillator: mass must be 1 or 2 (got " + std::to_string(which) + ")");
  if (!(p_.m1 > 0 && p_.m2 > 0 && p_.k1 > 0 && p_.k12 > 0 && p_.k2 > 0))
    throw UserError("oscillator: masses and spring stiffnesses must all be > 0");
  const std::size_t i = std::size_t(which - 1);
  state_.x = p_.x0[i];
  state_.v = p_.v0[i];
}

double OscillatorMass::mass() const { return which_ == 1 ? p_.m1 : p_.m2; }
double OscillatorMass::own_stiffness() const { return which_ == 1 ? p_.k1 : p_.k2 + p_.k12; }
// Mass 1 feels the spring force F it receives; mass 2 feels k12 x1 (its own -k12 x2 is in
// own_stiffness).
double OscillatorMass::load_from_partner(double partner) const {
  return which_ == 1 ? partner : p_.k12 * partner;
}
// Mass 1 sends its position; mass 2 the force of the k12 spring on mass 1, k12 (x2 - x1).
double OscillatorMass::output(double partner_now) const {
  return which_ == 1 ? state_.x : p_.k12 * (state_.x - partner_now);
}

void OscillatorMass::step(double dt, double f_next) {
  // Newmark beta = 1/4, gamma = 1/2: (m + dt^2/4 k) a1 = f1 - k (x + dt v + dt^2/4 a).
  const double k = own_stiffness();
  const double h = 0.25 * dt * dt;
  const double predictor = state_.x + dt * state_.v + h * state_.a;
  const double a1 = (f_next - k * predictor) / (mass() + h * k);
  state_.x = predictor + h * a1;
  state_.v += 0.5 * dt * (state_.a + a1);
  state_.a = a1;
}

double OscillatorMass::advance(const coupling::WindowRequest& request,
                               std::optional<double> received) {
  // (built only on error: no allocation per window)
  const auto who = [&] { return "oscillator mass " + std::to_string(which_); };
  if (request.t1 == request.t0) {  // initialisation: record, do not step
    substeps_last_ = 0;
    if (received) {
      partner_last_ = *received;
      has_partner_last_ = true;
      // Consistent initial acceleration m a = f(partner) - k x.
      state_.a = (load_from_partner(partner_last_) - own_stiffness() * state_.x) / mass();
    }
    if (which_ == 2 && !has_partner_last_)
      throw UserError(who() + ": the force on mass 1 needs mass 1's position; it was not sent");
    return output(partner_last_);
  }
  if (!(request.t1 > request.t0)) throw UserError(who() + ": window with t1 < t0");
  if (!received)
    throw UserError(who() + ": Advance for window " + std::to_string(request.window) +
                    " carried no partner value (field '" +
                    (which_ == 1 ? force_field : position_field) + "')");
  if (request.iteration == 0) {
    // A new window: the previous one was accepted; its last received value is the partner's
    // value at t0.
    state_.partner_t0 = has_partner_last_ ? partner_last_ : *received;
    if (!state_.has_partner_t0 && !has_partner_last_)
      state_.a = (load_from_partner(state_.partner_t0) - own_stiffness() * state_.x) / mass();
    state_.has_partner_t0 = true;
    if (request.implicit) saved_ = state_;
    window_last_ = request.window;
  } else {
    if (!request.implicit || window_last_ != request.window)
      throw UserError(who() + ": iteration " + std::to_string(request.iteration) + " of window " +
                      std::to_string(request.window) +
                      " without iteration 0 of an implicit window before it");
    state_ = saved_;
  }
  partner_last_ = *received;
  has_partner_last_ = true;

  const double span = request.t1 - request.t0;
  const double max_dt = request.max_dt > 0.0 ? request.max_dt : span;
  // Equal substeps, k = ceil(span / max_dt) (a relative slack of 1e-12 absorbs round-off).
  const auto k = std::int64_t(std::max(1.0, std::ceil(span / max_dt * (1.0 - 1e-12))));
  const double dt = span / double(k);
  const double p0 = state_.partner_t0;
  const double p1 = partner_last_;
  for (std::int64_t s = 1; s <= k; ++s) {
    const double tau = double(s) / double(k);
    step(dt, load_from_partner(p0 + tau * (p1 - p0)));
  }
  substeps_last_ = k;
  substeps_total_ += k;
  return output(p1);
}

namespace {
constexpr std::size_t kWords = 17;
}

std::string OscillatorMass::save() const {
  const std::array<double, kWords> w = {double(which_),
                                        state_.x,
                                        state_.v,
                                        state_.a,
                                        state_.partner_t0,
                                        state_.has_partner_t0 ? 1.0 : 0.0,
                                        saved_.x,
                                        saved_.v,
                                        saved_.a,
                                        saved_.partner_t0,
                                        saved_.has_partner_t0 ? 1.0 : 0.0,
                                        partner_last_,
                                        has_partner_last_ ? 1.0 : 0.0,
                                        double(window_last_),
                                        double(substeps_last_),
                                        double(substeps_total_),
                                        0.0};
  std::string out(sizeof(w), '\0');
  std::memcpy(out.data(), w.data(), sizeof(w));
  return out;
}

void OscillatorMass::load(const std::string& bytes) {
  std::array<double, kWords> w{};
  if (bytes.size() != sizeof(w)) throw UserError("oscillator: checkpoint state has the wrong size");
  std::memcpy(w.data(), bytes.data(), sizeof(w));
  if (int(w[0]) != which_) throw UserError("oscillator: checkpoint is of the other mass");
  state_ = {w[1], w[2], w[3], w[4], w[5] != 0.0};
  saved_ = {w[6], w[7], w[8], w[9], w[10] != 0.0};
  partner_last_ = w[11];
  has_partner_last_ = w[12] != 0.0;
  window_last_ = std::int64_t(w[13]);
  substeps_last_ = std::int64_t(w[14]);
  substeps_total_ = std::int64_t(w[15]);
}

}  // namespace fsi::oscillator
