#pragma once
// One mass of the verification oscillator wall-k1-m1-k12-m2-k2-wall as a coupling participant.
// Mass 2 ("first", fluid-like) receives mass 1's position x1 and sends the spring force on
// mass 1, F = k12 (x2 - x1); mass 1 ("second", solid-like) receives F and sends x1.
// Each mass integrates itself with Newmark average acceleration (trapezoid, 2nd order), with
// the partner's value linearly interpolated over the window between its value at t0 (received
// last in the previous window) and the value received now (taken at t1); k substeps per window.
// Follows the WindowRequest rules of coupler/scheme_participant.hpp (save at iteration 0 of an
// implicit window, restore before later iterations, zero-length initialisation requests).
#include <optional>
#include <string>

#include "coupler/oscillator_exact.hpp"
#include "coupler/scheme_participant.hpp"

namespace fsi::oscillator {

class OscillatorMass {
 public:
  // which = 1 or 2; throws UserError otherwise.
  OscillatorMass(const coupling::OscillatorParams& params, int which);

  // One Advance: `received` is the partner's value (x1 for mass 2, F for mass 1), absent when
  // the request carried no data (first initialisation call). Returns the value to send back.
  double advance(const coupling::WindowRequest& request, std::optional<double> received);

  int which() const { return which_; }
  double position() const { return state_.x; }  // m
  double velocity() const { return state_.v; }  // m/s
  std::int64_t substeps_last() const { return substeps_last_; }
  std::int64_t substeps_total() const { return substeps_total_; }

  // Whole state (including the saved iteration state) as bytes, bitwise exact.
  std::string save() const;
  void load(const std::string& bytes);

  // Field names on the interface.
  static constexpr const char* position_field = "position";  // m, sent by mass 1
  static constexpr const char* force_field = "force";        // N, sent by mass 2

 private:
  struct State {
    double x = 0.0, v = 0.0, a = 0.0;  // own position, velocity, acceleration
    double partner_t0 = 0.0;           // partner value at window start
    bool has_partner_t0 = false;
  };
  double output(double partner_now) const;
  double own_stiffness() const;  // k1 for mass 1, k2 + k12 for mass 2
  double mass() const;
  double load_from_partner(double partner) const;  // external force from the partner value
  void step(double dt, double f_next);

  coupling::OscillatorParams p_;
  int which_;
  State state_;
  State saved_;
  double partner_last_ = 0.0;  // last received value
  bool has_partner_last_ = false;
  std::int64_t window_last_ = -1;
  std::int64_t substeps_last_ = 0;
  std::int64_t substeps_total_ = 0;
};

// In-process participant around an OscillatorMass (unit tests; the executable fsi-oscillator
// uses the same class behind the transport's participant API).
class OscillatorParticipant : public coupling::Participant {
 public:
  OscillatorParticipant(const coupling::OscillatorParams& params, int which);
  std::string name() const override;
  void start_advance(const coupling::WindowRequest& request,
                     const coupling::InterfaceData& in) override;
  coupling::WindowResult finish_advance(coupling::InterfaceData& out) override;
  OscillatorMass& mass() { return mass_; }
  const OscillatorMass& mass() const { return mass_; }

 private:
  OscillatorMass mass_;
  double pending_ = 0.0;
  double pending_time_ = 0.0;
  coupling::WindowResult pending_result_{};
};

}  // namespace fsi::oscillator
