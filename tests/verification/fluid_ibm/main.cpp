// fluid_ibm_verify CASE CONFIG_DIR OUT_DIR: one immersed-boundary verification case (cases.cpp);
// writes OUT_DIR/metrics.json and exits 1 when a tolerance is missed.
#include <mpi.h>

#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cases.hpp"

int main(int argc, char** argv) {
  using namespace fsi::fluid::ibm_verify;
  const std::map<std::string, std::function<int(const Context&)>> cases = {
      {"array", array_case}, {"dilute", dilute_case}, {"resolution", resolution_case},
      {"retraction", retraction_case}, {"single", [&](const Context& c) {
         return single_case(c, std::vector<std::string>(argv + 4, argv + argc));
       }}};
  if (argc < 4 || !cases.count(argv[1])) {
    std::cerr << "usage: fluid_ibm_verify CASE CONFIG_DIR OUT_DIR; cases:";
    for (const auto& [k, v] : cases) std::cerr << " " << k;
    std::cerr << std::endl;
    return 2;
  }
  MPI_Init(&argc, &argv);
  Context ctx;
  ctx.config_dir = argv[2];
  ctx.out_dir = argv[3];
  MPI_Comm_rank(MPI_COMM_WORLD, &ctx.rank);
  int rc = 1;
  try {
    rc = cases.at(argv[1])(ctx);
  } catch (const std::exception& e) {
    std::cerr << "fluid_ibm_verify " << argv[1] << ": " << e.what() << std::endl;
    rc = 1;
  }
  MPI_Finalize();
  return rc;
}
