#include <sstream>

#include "coupler/coupler_driver.hpp"
#include "coupler/coupler_schema.hpp"
#include "coupler/peer_participant.hpp"
#include "coupler/phase_plan.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"

namespace fsi::coupling {

LaunchPlan check_scene(fsi::config::Scene& scene) {
  const bool has_coupling = scene.has("coupling");
  scene.validate(fsi::config::common_schema(), {"*"});
  LaunchPlan plan;
  std::vector<std::string> names;
  std::vector<std::string> owned;  // top-level sections validated by the participant programs
  for (const auto& p : scene.tables("participant")) {
    const std::string name = p.string("name");
    for (const auto& n : names)
      if (n == name) p.fail("name", "two participants are named '" + name + "'");
    for (const char* reserved : {"run", "participant", "output", "checkpoint", "coupling", "schedule",
                                 "verification", "coupler"})
      if (name == reserved) p.fail("name", "'" + name + "' is a reserved section name");
    names.push_back(name);
    for (const auto& extra : p.strings("sections")) owned.push_back(extra);
    parse_field_specs(p.strings("sends"));
    plan.participants.push_back({name, p.string("program"), std::to_string(p.integer("ranks")), p.string("role")});
  }
  if (names.empty()) {
    // A single-solver scene may leave [[participant]] out: [fluid] alone runs fsi-fluid, [solid]
    // alone fsi-solid.
    const bool fluid = scene.has("fluid"), solid = scene.has("solid");
    if (fluid == solid || has_coupling)
      throw UserError(scene.file() + ": no [[participant]] given (only a scene with just [fluid] or just [solid] "
                                     "may leave it out)");
    const std::string name = fluid ? "fluid" : "solid";
    names.push_back(name);
    plan.participants.push_back({name, "fsi-" + name, "1", name});
  }
  owned.insert(owned.end(), names.begin(), names.end());
  plan.launch = scene.table("run").string("launch");
  plan.standalone = names.size() == 1 && !has_coupling;
  if (plan.standalone) {
    scene.validate({}, owned);  // the top-level check only
    return plan;
  }
  scene.validate(coupler_schema(), owned);
  if (names.size() != 2)
    throw UserError(scene.file() + ": a coupled scene needs exactly two [[participant]] entries, found " +
                    std::to_string(names.size()));
  const auto c = scene.table("coupling");
  const std::string first = c.string("first");
  if (!first.empty() && first != names[0] && first != names[1])
    c.fail("first", "'" + first + "' is not a participant (" + names[0] + ", " + names[1] + ")");
  for (const auto& phase : make_phases(scene))  // validates the schedule
    for (const auto& [who, settings] : phase.settings)
      if (who != names[0] && who != names[1])
        throw UserError(scene.file() + ": [[schedule]] '" + phase.name + "' has settings for '" + who +
                        "', which is not a participant (" + names[0] + ", " + names[1] + ")");
  return plan;
}

std::string LaunchPlan::json() const {
  std::ostringstream j;
  j << "{\"standalone\": " << (standalone ? "true" : "false") << ", \"launch\": \"" << launch
    << "\", \"participants\": [";
  for (std::size_t i = 0; i < participants.size(); ++i) {
    const auto& p = participants[i];
    j << (i ? ", " : "") << "{\"name\": \"" << json_escape(p[0]) << "\", \"program\": \"" << json_escape(p[1])
      << "\", \"ranks\": " << p[2] << ", \"role\": \"" << p[3] << "\"}";
  }
  j << "]}";
  return j.str();
}

}  // namespace fsi::coupling
