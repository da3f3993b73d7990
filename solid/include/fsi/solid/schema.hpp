#pragma once
// Scene schema of the solid participant: [solid], [[solid.shape]], [[solid.region]],
// [[solid.wall]]. One table per section holds each key's type, default, unit, range and doc.
#include "fsi/config.hpp"

namespace fsi::solid {

const config::Schema& solid_schema();

}  // namespace fsi::solid
