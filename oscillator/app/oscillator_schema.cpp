#include "oscillator_schema.hpp"

namespace fsi::oscillator {

using fsi::config::Type;

fsi::config::Schema oscillator_schema(const std::string& name) {
  return {
      {"oscillator",
       "The verification oscillator wall-k1-m1-k12-m2-k2-wall (both masses read it).",
       {
           {"m1", Type::Real, "1.0", "kg", "Mass 1.", 0.0, {}, {}, true},
           {"m2", Type::Real, "1.0", "kg", "Mass 2.", 0.0, {}, {}, true},
           {"k1", Type::Real, "1.0", "N/m", "Spring wall - mass 1.", 0.0, {}, {}, true},
           {"k12", Type::Real, "1.0", "N/m", "Coupling spring mass 1 - mass 2.", 0.0, {}, {}, true},
           {"k2", Type::Real, "1.0", "N/m", "Spring mass 2 - wall.", 0.0, {}, {}, true},
           {"x0", Type::RealList, "[1.0, 0.0]", "m", "Initial positions (mass 1, mass 2)."},
           {"v0", Type::RealList, "[0.0, 0.0]", "m/s", "Initial velocities (mass 1, mass 2)."},
       }},
      {name,
       "One mass of the oscillator as a participant.",
       {
           {"mass", Type::Int, "", "", "Which mass this participant is (1 or 2).", 1.0, 2.0},
           {"trajectory", Type::Bool, "true", "", "Write NAME.csv: t, x, v, x_exact per window."},
       }},
  };
}

OscillatorParams oscillator_params(const fsi::config::Scene& scene) {
  const auto t = scene.table("oscillator");
  OscillatorParams p;
  p.m1 = t.real("m1");
  p.m2 = t.real("m2");
  p.k1 = t.real("k1");
  p.k12 = t.real("k12");
  p.k2 = t.real("k2");
  const auto x0 = t.reals("x0"), v0 = t.reals("v0");
  if (x0.size() != 2) t.fail("x0", "needs two values (mass 1, mass 2)");
  if (v0.size() != 2) t.fail("v0", "needs two values (mass 1, mass 2)");
  p.x0 = {x0[0], x0[1]};
  p.v0 = {v0[0], v0[1]};
  return p;
}

}  // namespace fsi::oscillator
