// Atomic files, metrics.json and history.csv (see fsi/output.hpp).
#include "fsi/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "fsi/error.hpp"

namespace fsi {

namespace {

std::string reason() { return std::strerror(errno); }

// Writes all n bytes (write(2) may write fewer); false with errno set on failure.
bool write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = ENOSPC;
      return false;
    }
    data += w;
    n -= std::size_t(w);
  }
  return true;
}

}  // namespace

void remove_quietly(const std::filesystem::path& path) noexcept {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw UserError("cannot write '" + path.string() + "': " + reason());
  // fsync before the rename: after a crash the new name holds the whole content, not a hole.
  const bool written = write_all(fd, content.data(), content.size()) && ::fsync(fd) == 0;
  const std::string why = written ? std::string() : reason();
  const bool closed = ::close(fd) == 0;
  if (!written || !closed) {
    const std::string close_why = closed ? std::string() : reason();
    remove_quietly(tmp);
    throw UserError("cannot write '" + path.string() + "': " + (written ? close_why : why));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    remove_quietly(tmp);
    throw UserError("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  }
}

bool Check::passed() const {
  if (!std::isfinite(value)) return false;
  switch (kind) {
    case Kind::AbsDiff: return std::abs(value - reference) <= tolerance;
    case Kind::RelDiff: return std::abs(value - reference) <= tolerance * std::abs(reference);
    case Kind::AtMost: return value <= reference;
    case Kind::AtLeast: return value >= reference;
  }
  return false;
}

bool Metrics::passed() const {
  for (const auto& c : checks_)
    if (!c.passed()) return false;
  return true;
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}

namespace {
std::string number(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no NaN/Inf
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}
const char* kind_name(Check::Kind k) {
  switch (k) {
    case Check::Kind::AbsDiff: return "abs";
    case Check::Kind::RelDiff: return "rel";
    case Check::Kind::AtMost: return "at_most";
    case Check::Kind::AtLeast: return "at_least";
  }
  return "?";
}
}  // namespace

std::string Metrics::to_json(double wall_time_s) const {
  std::ostringstream j;
  j << "{\n  \"scene\": \"" << json_escape(scene_) << "\",\n  \"passed\": " << (passed() ? "true" : "false")
    << ",\n  \"wall_time_s\": " << number(wall_time_s) << ",\n  \"checks\": [";
  for (std::size_t i = 0; i < checks_.size(); ++i) {
    const Check& c = checks_[i];
    j << (i ? "," : "") << "\n    {\"name\": \"" << json_escape(c.name) << "\", \"value\": " << number(c.value)
      << ", \"reference\": " << number(c.reference) << ", \"tolerance\": " << number(c.tolerance)
      << ", \"kind\": \"" << kind_name(c.kind) << "\", \"passed\": " << (c.passed() ? "true" : "false") << "}";
  }
  j << "\n  ],\n  \"values\": {";
  for (std::size_t i = 0; i < values_.size(); ++i)
    j << (i ? "," : "") << "\n    \"" << json_escape(values_[i].first) << "\": " << number(values_[i].second);
  j << "\n  }\n}\n";
  return j.str();
}

void Metrics::write(const std::filesystem::path& path, double wall_time_s) const {
  write_file_atomic(path, to_json(wall_time_s));
}

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns, bool append)
    : path_(path), ncols_(columns.size()) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644);
  if (fd_ < 0) throw UserError("cannot write '" + path.string() + "': " + reason());
  struct stat st {};
  good_size_ = ::fstat(fd_, &st) == 0 ? static_cast<long long>(st.st_size) : 0;
  line_.reserve(32 * (ncols_ + 1));
  if (good_size_ == 0) {
    for (std::size_t i = 0; i < columns.size(); ++i) line_ += (i ? "," : "") + columns[i];
    line_ += '\n';
    try {
      write_line(0);
    } catch (...) {
      ::close(fd_);
      fd_ = -1;
      throw;
    }
  }
}

CsvWriter::~CsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvWriter::write_line(long long row_number) {
  if (!write_all(fd_, line_.data(), line_.size())) {
    const std::string why = reason();
    // Cut a partly written row off, so the file stays a valid table of complete rows.
    const bool cut = ::ftruncate(fd_, good_size_) == 0;
    const std::string what = row_number == 0 ? "the header" : "row " + std::to_string(row_number);
    throw UserError("cannot write " + what + " to '" + path_.string() + "': " + why + " (" +
                    (cut ? "the file keeps its " + std::to_string(rows_) + " complete rows"
                         : "the file may end with a partial row") +
                    ")");
  }
  good_size_ += static_cast<long long>(line_.size());
  line_.clear();
}

void CsvWriter::row(const std::vector<double>& values) { row(std::span<const double>(values)); }

void CsvWriter::row(std::span<const double> values) {
  FSI_ASSERT(values.size() == ncols_);
  line_.clear();
  char buf[32];
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) line_ += ',';
    // shortest text that reads back to the same double (exact, like %.17g but shorter)
    const auto r = std::to_chars(buf, buf + sizeof buf, values[i]);
    line_.append(buf, r.ptr);
  }
  line_ += '\n';
  write_line(rows_ + 1);
  ++rows_;
}

void copy_csv_rows_before(const std::filesystem::path& from, const std::filesystem::path& to,
                          std::int64_t next_index) {
  std::ifstream in(from);
  std::string line, kept;
  if (!std::getline(in, line)) return;
  kept += line + "\n";
  for (long long n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::int64_t index = 0;
    const auto r = std::from_chars(line.data(), line.data() + line.size(), index);
    if (r.ec != std::errc() || (r.ptr != line.data() + line.size() && *r.ptr != ','))
      throw UserError("'" + from.string() + "' line " + std::to_string(n) +
                      ": expected a row starting with an integer index");
    if (index < next_index) kept += line + "\n";
  }
  if (in.bad()) throw UserError("cannot read '" + from.string() + "': " + reason());
  write_file_atomic(to, kept);
}

}  // namespace fsi
