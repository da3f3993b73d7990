#pragma once
// Run outputs: atomic files, metrics.json for verification checks, history.csv rows.
#include <cstdint>
#include <filesystem>
#include <fstream>  // kept for users that rely on it
#include <span>
#include <string>
#include <vector>

namespace fsi {

// Writes `content` to `path` via a temporary file in the same directory, fsync and rename(2), so
// a reader never sees a partial file. Every write, the fsync and the close are checked; on any
// failure the temporary is removed and UserError names `path` and the system's reason (e.g.
// "No space left on device"); an existing `path` is left as it was.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// Removes a temporary file or directory left by a failed write; never throws (error paths).
void remove_quietly(const std::filesystem::path& path) noexcept;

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

// history.csv and other per-step tables: a header row then one row per step/window, each row
// written straight to the file (no buffering: a crash loses at most the row being written).
// Every write is checked: on failure (disk full) the file is cut back to its last complete row
// and UserError names the file, the row count and the system's reason, so a table is never
// truncated silently. Rows are formatted into a reused buffer (no allocation per row).
class CsvWriter {
 public:
  // append: continue an existing file (no header unless the file is empty or missing).
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
            bool append = false);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void row(const std::vector<double>& values);
  void row(std::span<const double> values);
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_line(long long row_number);  // 0: the header
  std::filesystem::path path_;
  int fd_ = -1;
  std::size_t ncols_;
  std::string line_;      // the row being written, capacity kept between rows
  long long good_size_ = 0;  // bytes of complete rows in the file
  long long rows_ = 0;
};

// Copies the header and the rows of the CSV `from` whose first column is below `next_index`
// (the history of an earlier run up to its checkpoint) to `to`, atomically. A missing or empty
// `from` writes nothing. Throws UserError naming the file that failed.
void copy_csv_rows_before(const std::filesystem::path& from, const std::filesystem::path& to,
                          std::int64_t next_index);

// JSON string escaping for the small hand-written JSON documents we emit.
std::string json_escape(const std::string& s);

}  // namespace fsi
