#pragma once
// One mass of the verification oscillator wall-k1-m1-k12-m2-k2-wall as a coupling participant.
// Mass 2 ("first", fluid-like) receives mass 1's position x1 and sends the spring force on
// mass 1, F = k12 (x2 - x1); mass 1 ("second", solid-like) receives F and sends x1.
// Each mass integrates itself with Newmark average acceleration (trapezoid, 2nd order), with
// the partner's value linearly interpolated over the window between its value at t0 (received
// last in the previous window) and the value received now (taken at t1), in the window's
// substeps (fsi::Window, chosen by the serve rules of fsi/coupled_solver.hpp). Zero-length
// windows (the initial exchange) record the partner's value without stepping.
#include <cstdint>
#include <optional>
#include <string>

#include "fsi/coupled_solver.hpp"
#include "oscillator/exact.hpp"

namespace fsi::oscillator {

class OscillatorMass {
 public:
  // which = 1 or 2; throws UserError otherwise.
  OscillatorMass(const OscillatorParams& params, int which);

  // One Advance: `received` is the partner's value (x1 for mass 2, F for mass 1), absent when
  // the request carried no data (first initialisation call). Returns the value to send back.
  double advance(const fsi::Window& window, std::optional<double> received);

  int which() const { return which_; }
  double position() const { return state_.x; }  // m
  double velocity() const { return state_.v; }  // m/s
  double time() const { return state_.t; }      // s
  std::int64_t substeps_total() const { return substeps_total_; }

  // Implicit windows: the state before the window's iteration 0, and back (bitwise).
  void save_state() { saved_ = state_; }
  void restore_state() { state_ = saved_; }

  // Whole state (including the saved iteration state) as bytes, bitwise exact.
  std::string save() const;
  void load(const std::string& bytes);

  // Field names on the interface.
  static constexpr const char* position_field = "position";  // m, sent by mass 1
  static constexpr const char* force_field = "force";        // N, sent by mass 2
  const char* sends() const { return which_ == 1 ? position_field : force_field; }
  const char* receives() const { return which_ == 1 ? force_field : position_field; }

 private:
  struct State {
    double t = 0.0;                    // s, time of the state
    double x = 0.0, v = 0.0, a = 0.0;  // own position, velocity, acceleration
    double partner_t0 = 0.0;           // partner value at window start
    bool has_partner_t0 = false;
    double partner_last = 0.0;  // last received value (the partner's value at the next t0)
    bool has_partner_last = false;
  };
  double output(double partner_now) const;
  double own_stiffness() const;  // k1 for mass 1, k2 + k12 for mass 2
  double mass() const;
  double load_from_partner(double partner) const;  // external force from the partner value
  void step(double dt, double f_next);

  OscillatorParams p_;
  int which_;
  State state_;
  State saved_;
  std::int64_t substeps_total_ = 0;
};

}  // namespace fsi::oscillator
