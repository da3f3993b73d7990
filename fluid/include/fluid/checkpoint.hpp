#pragma once
// Checkpoints: one parallel HDF5 file per checkpoint (u, v, w on their faces, p, time, step,
// mean pressure gradient), written as "<file>.tmp" then renamed, so the last complete
// checkpoint survives a crash or a blow-up. Reading works on any rank count (each rank reads
// its block by hyperslab): the same rank count continues bitwise identically.
#include <mpi.h>

#include <filesystem>

#include "fluid/grid.hpp"
#include "fluid/state.hpp"

namespace fsi::fluid {

void write_checkpoint(const std::filesystem::path& file, const FluidState& s, const Grid& grid,
                      MPI_Comm comm);
// Reads interior values into s (ghosts are not set; fill them afterwards). Throws UserError if
// the file is missing or its grid differs from `grid`.
void read_checkpoint(const std::filesystem::path& file, FluidState& s, const Grid& grid,
                     MPI_Comm comm);

// Checkpoint file of a step inside a run directory: DIR/checkpoints/fluid_<step>.h5.
std::filesystem::path checkpoint_path(const std::filesystem::path& out_dir, std::int64_t step);
// `where` is a checkpoint file or a run directory (its newest checkpoint is used).
std::filesystem::path find_checkpoint(const std::filesystem::path& where);
// Deletes all but the newest `keep` checkpoints of a run directory (rank 0 only).
void prune_checkpoints(const std::filesystem::path& out_dir, int keep);

}  // namespace fsi::fluid
