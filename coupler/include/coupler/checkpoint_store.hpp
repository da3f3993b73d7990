#pragma once
// Checkpoint directories of a run: OUT/checkpoints/window_<N>/. A checkpoint is written into
// window_<N>.partial/ (every participant its files, the coupler its state); once all have
// answered, the coupler writes manifest.sha256 (size and SHA-256 of every file) atomically as
// the last file and renames the directory to window_<N>/, so an interrupted checkpoint is never
// picked up. A failed checkpoint removes its partial directory. A restart takes the newest
// checkpoint whose files match their manifest and reports the ones it skipped and why.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fsi::coupling {

class CheckpointStore {
 public:
  // One checkpoint being written: its partial directory is removed (files and all) unless
  // commit() succeeded, so a failure (a participant's error, a full disk) leaves nothing behind.
  class Pending {
   public:
    Pending(const CheckpointStore& store, std::int64_t window);
    ~Pending();
    Pending(const Pending&) = delete;
    Pending& operator=(const Pending&) = delete;
    const std::filesystem::path& dir() const { return partial_; }
    // Writes the coupler's state and the manifest, renames to window_<N>/, prunes the oldest
    // complete checkpoints beyond `keep`. Returns the final directory.
    std::filesystem::path commit(const std::string& coupler_state);

   private:
    const CheckpointStore& store_;
    std::int64_t window_;
    std::filesystem::path partial_;
    bool committed_ = false;
  };

  // The checkpoint a restart uses and the newer ones it passed over ("window_000000009: why").
  struct Choice {
    std::filesystem::path dir;
    std::vector<std::string> skipped;
  };

  CheckpointStore(std::filesystem::path run_dir, int keep);
  Pending begin(std::int64_t window) const { return Pending(*this, window); }

  // The newest checkpoint under run_dir/checkpoints that verifies against its manifest. Throws
  // UserError listing every candidate and what is wrong with it when none verifies.
  static Choice newest_intact(const std::filesystem::path& run_dir);
  // Checks a checkpoint directory against its manifest: "" when every listed file exists with
  // the listed size and SHA-256, otherwise the first problem found (naming the file).
  static std::string verify(const std::filesystem::path& checkpoint_dir);
  static std::string read_coupler_state(const std::filesystem::path& checkpoint_dir);

  static constexpr const char* manifest_name = "manifest.sha256";

 private:
  std::filesystem::path root_;
  int keep_;
};

}  // namespace fsi::coupling
