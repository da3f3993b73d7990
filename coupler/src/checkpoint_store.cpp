#include "coupler/checkpoint_store.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/output.hpp"

namespace fsi::coupling {
namespace fs = std::filesystem;

namespace {
constexpr const char* kPrefix = "window_";
constexpr const char* kStateFile = "coupler.state";

std::string dir_name(std::int64_t window) {
  std::ostringstream s;
  s << kPrefix;
  s.width(9);
  s.fill('0');
  s << window;
  return s.str();
}

std::vector<fs::path> complete(const fs::path& root) {
  std::vector<fs::path> out;
  if (!fs::is_directory(root)) return out;
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string n = e.path().filename().string();
    if (e.is_directory() && n.rfind(kPrefix, 0) == 0 && n.find('.') == std::string::npos &&
        fs::exists(e.path() / kStateFile))
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

CheckpointStore::CheckpointStore(fs::path run_dir, int keep) : root_(std::move(run_dir) / "checkpoints"), keep_(keep) {}

fs::path CheckpointStore::begin(std::int64_t window) const {
  const fs::path partial = root_ / (dir_name(window) + ".partial");
  fs::remove_all(partial);
  fs::create_directories(partial);
  return partial;
}

fs::path CheckpointStore::commit(std::int64_t window, const std::string& coupler_state) const {
  const fs::path partial = root_ / (dir_name(window) + ".partial");
  const fs::path final_dir = root_ / dir_name(window);
  write_file_atomic(partial / kStateFile, coupler_state);
  fs::remove_all(final_dir);
  fs::rename(partial, final_dir);
  auto all = complete(root_);
  for (std::size_t i = 0; i + std::size_t(keep_) < all.size(); ++i) fs::remove_all(all[i]);
  return final_dir;
}

std::optional<fs::path> CheckpointStore::latest(const fs::path& run_dir) {
  auto all = complete(run_dir / "checkpoints");
  if (all.empty()) return std::nullopt;
  return all.back();
}

std::string CheckpointStore::read_coupler_state(const fs::path& checkpoint_dir) {
  std::ifstream in(checkpoint_dir / kStateFile, std::ios::binary);
  if (!in) throw UserError("checkpoint '" + checkpoint_dir.string() + "' has no coupler state");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace fsi::coupling
