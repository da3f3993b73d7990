// Checkpoint directories with per-file SHA-256 manifests (see coupler/checkpoint_store.hpp).
#include "coupler/checkpoint_store.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "fsi/checksum.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"

namespace fsi::coupling {
namespace fs = std::filesystem;

namespace {
constexpr const char* kPrefix = "window_";
constexpr const char* kStateFile = "coupler.state";
constexpr const char* kManifestMagic = "fsi-checkpoint-manifest v1";

std::string dir_name(std::int64_t window) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%09lld", kPrefix, static_cast<long long>(window));
  return buf;
}

// Checkpoint directories (window_<N>, no suffix) under root, oldest first.
std::vector<fs::path> candidates(const fs::path& root) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    const std::string n = e.path().filename().string();
    if (e.is_directory() && n.rfind(kPrefix, 0) == 0 && n.find('.') == std::string::npos) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Manifest text: the magic line, then "<sha256> <bytes> <relative path>" per file, sorted.
std::string make_manifest(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir));
  std::sort(files.begin(), files.end());
  std::string text = std::string(kManifestMagic) + "\n";
  for (const auto& rel : files) {
    const fs::path p = dir / rel;
    text += sha256_file(p) + " " + std::to_string(fs::file_size(p)) + " " + rel.generic_string() + "\n";
  }
  return text;
}
}  // namespace

CheckpointStore::CheckpointStore(fs::path run_dir, int keep) : root_(std::move(run_dir) / "checkpoints"), keep_(keep) {}

CheckpointStore::Pending::Pending(const CheckpointStore& store, std::int64_t window)
    : store_(store), window_(window), partial_(store.root_ / (dir_name(window) + ".partial")) {
  std::error_code ec;
  fs::remove_all(partial_, ec);
  if (!ec) fs::create_directories(partial_, ec);
  if (ec) throw UserError("cannot create checkpoint directory '" + partial_.string() + "': " + ec.message());
}

CheckpointStore::Pending::~Pending() {
  if (!committed_) remove_quietly(partial_);
}

fs::path CheckpointStore::Pending::commit(const std::string& coupler_state) {
  const fs::path final_dir = store_.root_ / dir_name(window_);
  write_file_atomic(partial_ / kStateFile, coupler_state);
  // Last: the manifest over every participant's files and the coupler's state.
  write_file_atomic(partial_ / manifest_name, make_manifest(partial_));
  std::error_code ec;
  fs::remove_all(final_dir, ec);
  if (!ec) fs::rename(partial_, final_dir, ec);
  if (ec) throw UserError("cannot complete checkpoint '" + final_dir.string() + "': " + ec.message());
  committed_ = true;
  auto all = candidates(store_.root_);
  for (std::size_t i = 0; i + std::size_t(store_.keep_) < all.size(); ++i) remove_quietly(all[i]);
  return final_dir;
}

std::string CheckpointStore::verify(const fs::path& dir) {
  std::ifstream in(dir / manifest_name);
  if (!in) return std::string(manifest_name) + " is missing (an incomplete checkpoint, or one from before manifests)";
  std::string line;
  if (!std::getline(in, line) || line != kManifestMagic)
    return std::string(manifest_name) + " line 1 is not '" + kManifestMagic + "' (damaged)";
  bool has_state = false;
  for (int n = 2; std::getline(in, line); ++n) {
    std::istringstream row(line);
    std::string sha, name;
    unsigned long long bytes = 0;
    if (!(row >> sha >> bytes) || sha.size() != 64 || !std::getline(row >> std::ws, name) || name.empty())
      return std::string(manifest_name) + " line " + std::to_string(n) + " is malformed (damaged)";
    const fs::path file = dir / name;
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec) return name + " is missing";
    if (size != bytes)
      return name + " has " + std::to_string(size) + " bytes, the manifest says " + std::to_string(bytes) +
             (size < bytes ? " (truncated)" : " (data appended)");
    std::string actual;
    try {
      actual = sha256_file(file);
    } catch (const UserError& e) {
      return e.what();
    }
    if (actual != sha) return name + " does not match its SHA-256 in the manifest (damaged)";
    has_state = has_state || name == kStateFile;
  }
  if (!has_state) return std::string(manifest_name) + " does not list " + kStateFile + " (damaged)";
  return {};
}

CheckpointStore::Choice CheckpointStore::newest_intact(const fs::path& run_dir) {
  const fs::path root = run_dir / "checkpoints";
  auto all = candidates(root);
  Choice choice;
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    const std::string problem = verify(*it);
    if (problem.empty()) {
      choice.dir = *it;
      return choice;
    }
    choice.skipped.push_back(it->filename().string() + ": " + problem);
  }
  std::string why;
  for (const auto& s : choice.skipped) why += "\n  " + s;
  throw UserError("--restart " + run_dir.string() + ": no intact checkpoint in " + root.string() +
                  (all.empty() ? " (none was written; set checkpoint.every or checkpoint.on_stop)" : ":" + why));
}

std::string CheckpointStore::read_coupler_state(const fs::path& checkpoint_dir) {
  std::ifstream in(checkpoint_dir / kStateFile, std::ios::binary);
  if (!in) throw UserError("checkpoint '" + checkpoint_dir.string() + "' has no coupler state");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace fsi::coupling
