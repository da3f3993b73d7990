#pragma once
// Scene schema of the fluid: [fluid] and [fluid.bc] (one table: name, type, default, unit,
// range, doc per parameter; shared/STYLE.md).
#include "fsi/config.hpp"

namespace fsi::fluid {

const fsi::config::Schema& fluid_schema();

}  // namespace fsi::fluid
