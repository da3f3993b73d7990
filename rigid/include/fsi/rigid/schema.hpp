#pragma once
// fsi-rigid's scene schema: the solid's section (so one scene runs with fsi-solid or fsi-rigid by
// changing the participant's program) plus the prescribed motion. Material keys are accepted and
// unused: a rigid body has no material.
#include "fsi/config.hpp"

namespace fsi::rigid {

const config::Schema& rigid_schema();

}  // namespace fsi::rigid
