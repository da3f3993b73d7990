#include "fsi/phase_settings.hpp"

#include "fsi/error.hpp"

namespace fsi::config {

void check_phase_settings(const Scene& scene, const std::string& participant,
                          const std::function<void(const std::string&, const std::string&)>& check) {
  if (!scene.has("schedule")) return;
  const std::string prefix = participant + ".";
  for (const auto& phase : scene.tables("schedule")) {
    if (!phase.has("settings")) continue;
    for (const auto& entry : phase.strings("settings")) {
      const auto eq = entry.find('=');
      if (entry.rfind(prefix, 0) != 0 || eq == std::string::npos) continue;  // another's; malformed: the coupler's
      try {
        check(entry.substr(prefix.size(), eq - prefix.size()), entry.substr(eq + 1));
      } catch (const UserError& e) {
        phase.fail("settings", std::string("[[schedule]] ") + e.what());
      }
    }
  }
}

}  // namespace fsi::config
