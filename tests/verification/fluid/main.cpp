// fluid_verify CASE CONFIG_DIR OUT_DIR [--slow]: one physics verification case of the fluid
// solver; writes OUT_DIR/metrics.json and exits 1 when a tolerance is missed.
#include <mpi.h>

#include <iostream>
#include <map>

#include "fsi/error.hpp"
#include "harness.hpp"

int main(int argc, char** argv) {
  using namespace fsi::fluid::verify;
  const std::map<std::string, Case> cases = {
      {"tgv", tgv},          {"poiseuille", poiseuille},           {"startup", startup},
      {"developing", developing}, {"divergence", divergence_free}, {"decomposition", decomposition},
      {"implicit", implicit_diffusion}, {"sweep", sweep}, {"cavity", cavity}, {"abc", abc_flow}};
  if (argc < 4 || !cases.count(argv[1])) {
    std::cerr << "usage: fluid_verify CASE CONFIG_DIR OUT_DIR [--slow]; cases:";
    for (const auto& [k, v] : cases) std::cerr << " " << k;
    std::cerr << std::endl;
    return 2;
  }
  MPI_Init(&argc, &argv);
  Context ctx;
  ctx.config_dir = argv[2];
  ctx.out_dir = argv[3];
  ctx.slow = argc > 4 && std::string(argv[4]) == "--slow";
  MPI_Comm_rank(MPI_COMM_WORLD, &ctx.rank);
  int rc = 1;
  try {
    rc = cases.at(argv[1])(ctx);
  } catch (const std::exception& e) {
    std::cerr << "fluid_verify " << argv[1] << ": " << e.what() << std::endl;
    rc = 1;
  }
  MPI_Finalize();
  return rc;
}
