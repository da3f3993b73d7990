#pragma once
// Scene sections of fsi-oscillator: [oscillator] (the whole two-mass system, shared by both
// participants so each can compute the exact solution) and [NAME] (which mass this one is).
#include "oscillator/exact.hpp"
#include "fsi/config.hpp"

namespace fsi::oscillator {

fsi::config::Schema oscillator_schema(const std::string& participant_name);
OscillatorParams oscillator_params(const fsi::config::Scene& scene);

}  // namespace fsi::oscillator
