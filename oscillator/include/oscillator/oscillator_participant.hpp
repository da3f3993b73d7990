#pragma once
// In-process participant around one oscillator mass (unit tests of the coupling schemes): the
// OscillatorSolver that fsi-oscillator serves, behind coupling::LocalParticipant, so the tests
// exercise the same per-Advance rules as the program. Names: "mass1", "mass2".
#include <string>

#include "coupler/local_participant.hpp"
#include "oscillator/oscillator_solver.hpp"

namespace fsi::oscillator {

class OscillatorParticipant final : public coupling::Participant {
 public:
  OscillatorParticipant(const OscillatorParams& params, int which);
  std::string name() const override { return local_.name(); }
  void start_advance(const fsi::AdvanceCommand& command, const fsi::InterfaceData& in) override {
    local_.start_advance(command, in);
  }
  fsi::DoneReport finish_advance(fsi::InterfaceData& out) override { return local_.finish_advance(out); }
  OscillatorMass& mass() { return solver_.mass(); }
  const OscillatorMass& mass() const { return solver_.mass(); }

 private:
  OscillatorSolver solver_;
  coupling::LocalParticipant local_;
};

}  // namespace fsi::oscillator
