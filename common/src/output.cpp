// Atomic files, metrics.json and history.csv (see fsi/output.hpp).
#include "fsi/output.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <unistd.h>

#include "fsi/error.hpp"

namespace fsi {

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw UserError("cannot write '" + tmp.string() + "'");
    out << content;
    out.flush();
    if (!out) throw UserError("write failed for '" + tmp.string() + "' (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw UserError("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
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
    : out_(path, append ? std::ios::app : std::ios::trunc), ncols_(columns.size()) {
  if (!out_) throw UserError("cannot write '" + path.string() + "'");
  out_ << std::setprecision(17);
  if (!append) {
    for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
    out_ << "\n";
    out_.flush();
  }
}

void CsvWriter::row(const std::vector<double>& values) {
  FSI_ASSERT(values.size() == ncols_);
  for (std::size_t i = 0; i < values.size(); ++i) out_ << (i ? "," : "") << values[i];
  out_ << "\n";
  out_.flush();
}

}  // namespace fsi
