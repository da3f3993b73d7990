#pragma once
// SHA-256 (FIPS 180-4) of byte strings and files: the per-file checksums of checkpoint
// manifests. Our own implementation (no crypto library in the project's package list); the
// digest is compared, never trusted for security.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace fsi {

class Sha256 {
 public:
  Sha256();
  void update(std::span<const std::byte> data);
  void update(const std::string& text);
  // Lower-case hex digest (64 characters); the object is spent afterwards.
  std::string hex_digest();

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes hashed so far
};

// SHA-256 of a whole file, read in 1 MiB pieces. Throws UserError naming the file when it
// cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace fsi
