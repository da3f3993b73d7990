#include "coupler/acceleration.hpp"

#include "acceleration_methods.hpp"
#include "fsi/error.hpp"

namespace fsi::coupling {

std::unique_ptr<Acceleration> make_acceleration(const AccelerationSettings& s) {
  if (!(s.relaxation > 0.0 && s.relaxation <= 1.0))
    throw UserError("coupling.acceleration.relaxation = " + std::to_string(s.relaxation) +
                    " is out of range: use a value in (0, 1]");
  if (s.method == "none") return make_constant_relaxation(1.0, "none");
  if (s.method == "constant") return make_constant_relaxation(s.relaxation, "constant");
  if (s.method == "aitken") return make_aitken(s.relaxation);
  if (s.method == "iqn-ils") return make_iqn_ils(s);
  throw UserError("unknown coupling acceleration '" + s.method +
                  "': use one of none, constant, aitken, iqn-ils");
}

}  // namespace fsi::coupling
