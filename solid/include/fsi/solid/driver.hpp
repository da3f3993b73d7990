#pragma once
// The standalone solid program: parse the command line, load and validate the scene, build
// the model and run it to solid.t_end with history, particle snapshots and checkpoints.
#include <mpi.h>

namespace fsi::solid {

// fsi-solid SCENE --out DIR [--set key=value]... [--check]; returns the exit code
// (0 ok, 1 user error or --check failure, 2 blow-up, 3 internal error).
int run_main(int argc, char** argv, MPI_Comm comm);

}  // namespace fsi::solid
