// fsi-solid SCENE --out DIR [--set key=value]... [--check]
#include <mpi.h>

#include "fsi/solid/driver.hpp"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const int rc = fsi::solid::run_main(argc, argv, MPI_COMM_WORLD);
  MPI_Finalize();
  return rc;
}
