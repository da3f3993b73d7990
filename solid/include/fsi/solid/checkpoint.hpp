#pragma once
// Checkpoints: positions, velocities and bond weights in global-id order (bond rows are sorted
// by partner id and ranks own contiguous id blocks, so the concatenated rank arrays are the
// global arrays), plus time, step, the broken-bond counters, the stable step in use and the
// quasi-static state (eroded particles, last solved load). Rank 0 writes one binary file
// atomically (temporary + rename). A restart rebuilds the model from the scene, reads the file
// (any rank count) and recomputes the forces from the restored state, which reproduces the
// forces of the uninterrupted run bit for bit: the same positions and bond weights give the
// same sums, and no bond can break again.
// The header (format FSISOL3) records the spacing and horizon factor; reading checks the file's
// exact size, the format, the geometry (naming solid.spacing / solid.horizon_factor when they
// changed) and that every value is finite, and throws UserError naming the file otherwise.
// Writing is collective in its errors too: a failure on rank 0 (a full disk) throws on all.
#include <filesystem>

namespace fsi::solid {

class SolidModel;

void write_checkpoint(const SolidModel& m, const std::filesystem::path& path);  // collective
void read_checkpoint(SolidModel& m, const std::filesystem::path& path);         // collective

}  // namespace fsi::solid
