#pragma once
#include <string>
#include <vector>

#include "fsi/solid/model.hpp"
#include "fsi/solid/schema.hpp"

namespace fsi::solid::test {

inline SolidParams params_from_text(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  auto scene = config::Scene::parse(toml, "test.toml", overrides);
  scene.validate(solid_schema(), {"*"});
  return params_from_scene(scene);
}

// A box [0, n Δ]^3 of n^3 particles with Δ = 1 mm (E = 1 GPa, ρ = 2500).
inline std::string box_scene(int nx, int ny, int nz, double spacing = 1e-3) {
  return "[solid]\nspacing = " + std::to_string(spacing) +
         "\n[[solid.shape]]\nkind = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [" + std::to_string(nx * spacing) + ", " +
         std::to_string(ny * spacing) + ", " + std::to_string(nz * spacing) + "]\n";
}

}  // namespace fsi::solid::test
