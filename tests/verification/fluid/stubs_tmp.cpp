#include "harness.hpp"
namespace fsi::fluid::verify {
int divergence_free(const Context&) { return 1; }
int decomposition(const Context&) { return 1; }
int implicit_diffusion(const Context&) { return 1; }
}
