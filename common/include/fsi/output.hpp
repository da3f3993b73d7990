#pragma once
// Run outputs: atomic files, metrics.json for verification checks, history.csv rows.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fsi {

// Writes `content` to `path` via a temporary file in the same directory and rename(2), so a
// reader never sees a partial file. Throws UserError on I/O failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// One verification check: passed = |value - reference| <= tolerance (Kind::AbsDiff),
// |value - reference| <= tolerance*|reference| (RelDiff), value <= reference (AtMost; tolerance
// is reported but unused) or value >= reference (AtLeast).
struct Check {
  enum class Kind { AbsDiff, RelDiff, AtMost, AtLeast };
  std::string name;
  double value;
  double reference;
  double tolerance;
  Kind kind = Kind::RelDiff;
  bool passed() const;
};

class Metrics {
 public:
  explicit Metrics(std::string scene) : scene_(std::move(scene)) {}
  void add(Check check) { checks_.push_back(std::move(check)); }
  // Extra measured numbers without a pass/fail (e.g. iteration counts), reported in "values".
  void value(const std::string& name, double v) { values_.emplace_back(name, v); }
  bool passed() const;
  // {"scene":…, "passed":bool, "wall_time_s":…, "checks":[{name,value,reference,tolerance,passed}],
  //  "values":{…}}
  std::string to_json(double wall_time_s) const;
  void write(const std::filesystem::path& path, double wall_time_s) const;
  const std::vector<Check>& checks() const { return checks_; }

 private:
  std::string scene_;
  std::vector<Check> checks_;
  std::vector<std::pair<std::string, double>> values_;
};

// history.csv: a header row then one row per step/window, flushed each row.
class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
            bool append = false);
  void row(const std::vector<double>& values);

 private:
  std::ofstream out_;
  std::size_t ncols_;
};

// JSON string escaping for the small hand-written JSON documents we emit.
std::string json_escape(const std::string& s);

}  // namespace fsi
