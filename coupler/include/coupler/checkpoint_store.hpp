#pragma once
// Checkpoint directories of a run: OUT/checkpoints/window_<N>/. A checkpoint is written into
// window_<N>.partial/ (every participant its files, the coupler its state) and renamed to
// window_<N>/ only when all have answered, so an interrupted checkpoint is never picked up.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace fsi::coupling {

class CheckpointStore {
 public:
  CheckpointStore(std::filesystem::path run_dir, int keep);
  // Creates (empty) and returns the partial directory for `window`.
  std::filesystem::path begin(std::int64_t window) const;
  // Writes the coupler's state and makes the checkpoint complete; prunes the oldest beyond keep.
  std::filesystem::path commit(std::int64_t window, const std::string& coupler_state) const;
  // The newest complete checkpoint under run_dir (nullopt when there is none).
  static std::optional<std::filesystem::path> latest(const std::filesystem::path& run_dir);
  static std::string read_coupler_state(const std::filesystem::path& checkpoint_dir);

 private:
  std::filesystem::path root_;
  int keep_;
};

}  // namespace fsi::coupling
