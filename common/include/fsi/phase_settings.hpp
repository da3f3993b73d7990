#pragma once
// A program's --check of the [[schedule]] settings addressed to it, so an unknown phase setting
// is refused before the run starts rather than when its phase begins.
#include <functional>
#include <string>

#include "fsi/config.hpp"

namespace fsi::config {

// Calls check(key, value) for every [[schedule]] setting "participant.key=value"; check throws
// UserError for a setting the program does not know, reported at the entry's file and line.
void check_phase_settings(const Scene& scene, const std::string& participant,
                          const std::function<void(const std::string&, const std::string&)>& check);

}  // namespace fsi::config
