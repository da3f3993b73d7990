#pragma once
// Constructors of the acceleration methods (private to fsi_coupling; make_acceleration picks).
#include <memory>

#include "coupler/acceleration.hpp"

namespace fsi::coupling {

std::unique_ptr<Acceleration> make_constant_relaxation(double omega, const std::string& name);
std::unique_ptr<Acceleration> make_aitken(double initial_omega);
std::unique_ptr<Acceleration> make_iqn_ils(const AccelerationSettings& settings);

}  // namespace fsi::coupling
