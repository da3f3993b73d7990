// fsi-solid SCENE --out DIR [--set key=value]... [--check]
#include <mpi.h>

#include "fsi/solid/coupled_run.hpp"
#include "fsi/solid/driver.hpp"

int main(int argc, char** argv) {
  if (fsi::solid::coupled_launch(argc, argv)) return fsi::solid::coupled_main(argc, argv);
  MPI_Init(&argc, &argv);
  const int rc = fsi::solid::run_main(argc, argv, MPI_COMM_WORLD);
  MPI_Finalize();
  return rc;
}
