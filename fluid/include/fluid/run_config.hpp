#pragma once
// Everything fsi-fluid reads from a validated scene, in typed form.
#include <array>
#include <cstdint>

#include "fluid/bc.hpp"
#include "fluid/init.hpp"
#include "fluid/settings.hpp"
#include "fsi/config.hpp"

namespace fsi::fluid {

struct RunConfig {
  std::array<int, 3> cells{};
  std::array<double, 3> length{};
  FluidSettings settings;
  BoundaryConditions bc;
  InitOptions init;
  double dt = 0.0;  // s, 0 = adaptive
  double cfl = 0.9;
  double max_dt = 0.0;
  bool allow_unstable_dt = false;
  double end_time = 0.0;  // s
  std::int64_t steps = 0;
  double steady_tolerance = 0.0;  // m/s², stop when max|Δu|/Δt falls below (0 = off)
  std::array<int, 2> decomposition{0, 0};
  double divergence_limit = 1e-8;
  double velocity_scale = 1.0;  // m/s
  int history_every = 1;
  unsigned fftw_flags = 0;
  // [output], [checkpoint]
  bool history = true;
  double progress_interval = 2.0;  // s of wall time between progress lines
  std::int64_t fields_every = 0;
  std::int64_t checkpoint_every = 0;
  bool checkpoint_on_stop = true;
  int checkpoint_keep = 2;
  std::string name = "run";
};

// Reads [fluid], [fluid.bc], [run], [output], [checkpoint] of a scene validated with
// fluid_schema() + common_schema(); throws UserError for inconsistent values (naming the key).
RunConfig read_run_config(const fsi::config::Scene& scene);

// The schemas fsi-fluid validates: common + fluid.
fsi::config::Schema fluid_program_schema();

}  // namespace fsi::fluid
