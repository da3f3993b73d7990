#pragma once
// Checkpoints: one parallel HDF5 file per checkpoint (u, v, w on their faces, p, time, step,
// mean pressure gradient), written as "<file>.tmp" then renamed, so the last complete
// checkpoint survives a crash or a blow-up. Reading works on any rank count (each rank reads
// its block by hyperslab): the same rank count continues bitwise identically.
#include <mpi.h>

#include <filesystem>

#include "fluid/grid.hpp"
#include "fsi/error.hpp"
#include "fluid/state.hpp"

namespace fsi::fluid {

void write_checkpoint(const std::filesystem::path& file, const FluidState& s, const Grid& grid,
                      MPI_Comm comm);
// The checkpoint was written for another scene (fluid.grid, fluid.length): no older checkpoint
// of the same run can help, so a restart stops here naming the key.
class CheckpointSceneMismatch : public fsi::UserError {
 public:
  using fsi::UserError::UserError;
};

// Reads interior values into s (ghosts are not set; fill them afterwards). Collective; every
// rank throws the same UserError naming the file and what is wrong when the file is missing,
// not HDF5, truncated or longer than its HDF5 structure, lacks an attribute or a dataset, or
// holds a value that is not finite; CheckpointSceneMismatch (naming the key) when its grid or
// domain differs from `grid`.
void read_checkpoint(const std::filesystem::path& file, FluidState& s, const Grid& grid,
                     MPI_Comm comm);
// Restores from `where` (a checkpoint file, or a run directory: its checkpoints newest first,
// skipping each one that cannot be read with a line on stdout saying why). Returns the file
// used; throws UserError listing every candidate's problem when none can be read.
std::filesystem::path restore_newest_checkpoint(const std::filesystem::path& where, FluidState& s,
                                                const Grid& grid, MPI_Comm comm);

// Checkpoint file of a step inside a run directory: DIR/checkpoints/fluid_<step>.h5.
std::filesystem::path checkpoint_path(const std::filesystem::path& out_dir, std::int64_t step);
// `where` is a checkpoint file or a run directory (its newest checkpoint is used).
std::filesystem::path find_checkpoint(const std::filesystem::path& where);
// Deletes all but the newest `keep` checkpoints of a run directory (rank 0 only).
void prune_checkpoints(const std::filesystem::path& out_dir, int keep);

}  // namespace fsi::fluid
