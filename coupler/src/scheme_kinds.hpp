#pragma once
// Constructors of the scheme variants (private to fsi_coupling; make_scheme picks by name).
#include <memory>

#include "coupler/scheme.hpp"

namespace fsi::coupling {

std::unique_ptr<CouplingScheme> make_explicit_scheme(bool serial, const SchemeSettings& settings,
                                                     Participant& first, Participant& second);
std::unique_ptr<CouplingScheme> make_implicit_scheme(bool serial, const SchemeSettings& settings,
                                                     Participant& first, Participant& second);

}  // namespace fsi::coupling
