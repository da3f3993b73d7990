// One oscillator mass: Newmark average acceleration (trapezoid) with the partner's value
// linearly interpolated over the window, k substeps (see mass.hpp).
#include "oscillator/mass.hpp"

#include <array>
#include <cmath>
#include <algorithm>
#include <cstring>

#include "fsi/error.hpp"

namespace fsi::oscillator {

OscillatorMass::OscillatorMass(const OscillatorParams& params, int which)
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

double OscillatorMass::advance(const fsi::Window& window, std::optional<double> received) {
  const fsi::AdvanceCommand& request = window.command;
  // (built only on error: no allocation per window)
  const auto who = [&] { return "oscillator mass " + std::to_string(which_); };
  if (window.substeps == 0) {  // initialisation (t1 == t0): record, do not step
    if (received) {
      state_.partner_last = *received;
      state_.has_partner_last = true;
      // Consistent initial acceleration m a = f(partner) - k x.
      state_.a = (load_from_partner(state_.partner_last) - own_stiffness() * state_.x) / mass();
    }
    if (which_ == 2 && !state_.has_partner_last)
      throw UserError(who() + ": the force on mass 1 needs mass 1's position; it was not sent");
    return output(state_.partner_last);
  }
  if (!received)
    throw UserError(who() + ": Advance for window " + std::to_string(request.window) +
                    " carried no partner value (field '" + receives() + "')");
  // The window starts here (every iteration of an implicit window starts from the state
  // save_state() took before the first): the last value received in the previous window is
  // the partner's value at t0.
  state_.partner_t0 = state_.has_partner_last ? state_.partner_last : *received;
  if (!state_.has_partner_t0 && !state_.has_partner_last)
    state_.a = (load_from_partner(state_.partner_t0) - own_stiffness() * state_.x) / mass();
  state_.has_partner_t0 = true;
  state_.partner_last = *received;
  state_.has_partner_last = true;

  const std::int64_t k = window.substeps;
  const double dt = window.dt;
  const double p0 = state_.partner_t0;
  const double p1 = state_.partner_last;
  for (std::int64_t s = 1; s <= k; ++s) {
    const double tau = double(s) / double(k);
    step(dt, load_from_partner(p0 + tau * (p1 - p0)));
  }
  substeps_total_ += k;
  state_.t = request.t1;  // the window edge exactly
  return output(p1);
}

namespace {
constexpr std::size_t kStateWords = 8;
constexpr std::size_t kWords = 2 + 2 * kStateWords;

void put(std::array<double, kWords>& w, std::size_t at, double t, double x, double v, double a, double p0,
         bool has_p0, double last, bool has_last) {
  const std::array<double, kStateWords> s = {t, x, v, a, p0, has_p0 ? 1.0 : 0.0, last, has_last ? 1.0 : 0.0};
  std::copy(s.begin(), s.end(), w.begin() + std::ptrdiff_t(at));
}
}  // namespace

std::string OscillatorMass::save() const {
  std::array<double, kWords> w{};
  w[0] = double(which_);
  put(w, 1, state_.t, state_.x, state_.v, state_.a, state_.partner_t0, state_.has_partner_t0, state_.partner_last,
      state_.has_partner_last);
  put(w, 1 + kStateWords, saved_.t, saved_.x, saved_.v, saved_.a, saved_.partner_t0, saved_.has_partner_t0,
      saved_.partner_last, saved_.has_partner_last);
  const std::int64_t total = substeps_total_;
  std::memcpy(&w[kWords - 1], &total, sizeof total);
  std::string out(sizeof(w), '\0');
  std::memcpy(out.data(), w.data(), sizeof(w));
  return out;
}

void OscillatorMass::load(const std::string& bytes) {
  std::array<double, kWords> w{};
  if (bytes.size() != sizeof(w)) throw UserError("oscillator: checkpoint state has the wrong size");
  std::memcpy(w.data(), bytes.data(), sizeof(w));
  if (int(w[0]) != which_) throw UserError("oscillator: checkpoint is of the other mass");
  const auto get = [&](std::size_t at) {
    return State{w[at], w[at + 1], w[at + 2], w[at + 3], w[at + 4], w[at + 5] != 0.0, w[at + 6], w[at + 7] != 0.0};
  };
  state_ = get(1);
  saved_ = get(1 + kStateWords);
  std::memcpy(&substeps_total_, &w[kWords - 1], sizeof substeps_total_);
}

}  // namespace fsi::oscillator
