#include "fsi/rigid/schema.hpp"

#include "fsi/solid/schema.hpp"

namespace fsi::rigid {

const config::Schema& rigid_schema() {
  using config::Type;
  static const config::Schema schema = [] {
    config::Schema s = solid::solid_schema();
    for (auto& section : s) {
      if (section.path != "solid") continue;
      section.doc += " Read by fsi-rigid as a rigid body: the shapes give its surface, `spacing` its "
                     "marker spacing; material, fracture, contact and time-step keys are unused.";
      section.params.push_back({.key = "motion", .type = Type::String, .default_toml = "\"fixed\"", .unit = "",
                                .doc = "fsi-rigid: prescribed motion",
                                .choices = {"fixed", "translating", "oscillating"}});
      section.params.push_back({.key = "motion_velocity", .type = Type::RealList,
                                .default_toml = "[0.0, 0.0, 0.0]", .unit = "m/s",
                                .doc = "fsi-rigid, translating: displacement = velocity · t"});
      section.params.push_back({.key = "motion_amplitude", .type = Type::RealList,
                                .default_toml = "[0.0, 0.0, 0.0]", .unit = "m",
                                .doc = "fsi-rigid, oscillating: displacement = amplitude · sin(2π f t + phase)"});
      section.params.push_back({.key = "motion_frequency", .type = Type::Real, .default_toml = "0.0",
                                .unit = "Hz", .doc = "fsi-rigid, oscillating: frequency f", .min = 0.0});
      section.params.push_back({.key = "motion_phase", .type = Type::Real, .default_toml = "0.0",
                                .unit = "rad", .doc = "fsi-rigid, oscillating: phase"});
      section.params.push_back({.key = "reference_point", .type = Type::RealList, .default_toml = "[]",
                                .unit = "m", .doc = "fsi-rigid: point the torque is taken about "
                                                    "([] = centre of the shapes' bounding box)"});
    }
    return s;
  }();
  return schema;
}

}  // namespace fsi::rigid
