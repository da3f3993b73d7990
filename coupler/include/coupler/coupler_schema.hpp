#pragma once
// Schema of the coupler's sections: [coupling], [coupling.acceleration],
// [coupling.convergence], [[schedule]] (phases).
#include "fsi/config.hpp"

namespace fsi::coupling {
const fsi::config::Schema& coupler_schema();
}
