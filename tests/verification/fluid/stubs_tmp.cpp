#include "harness.hpp"
namespace fsi::fluid::verify {
int implicit_diffusion(const Context&) { return 1; }
}
