// In-process participant around an OscillatorSolver (unit tests).
#include "oscillator/oscillator_participant.hpp"

namespace fsi::oscillator {

namespace {
OscillatorOutput no_files() {
  OscillatorOutput o;
  o.write_trajectory = false;
  o.write_files = false;
  return o;
}
}  // namespace

OscillatorParticipant::OscillatorParticipant(const OscillatorParams& params, int which)
    : solver_(params, which, which == 1 ? "mass1" : "mass2", no_files()), local_(solver_, solver_.name()) {}

}  // namespace fsi::oscillator
