#pragma once
// A participant's per-window metrics as a CSV next to its other outputs (OUT/<name>/
// window_metrics.csv): column t (s, the window's end) then the metric names in the order of the
// first row's map (sorted). The coupler's history.csv carries only its own columns, so this is
// where a scene's per-window results live. An implicit window writes a row per iteration; the
// last row with a given t is the accepted one (tools/porous_common.py keeps it). Only the rank
// that constructs it with `active` = true writes (rank 0); the file is created at the first row.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fsi/coupled_solver.hpp"
#include "fsi/output.hpp"

namespace fsi {

class WindowMetricsLog {
 public:
  WindowMetricsLog(std::filesystem::path path, bool active) : path_(std::move(path)), active_(active) {}
  // Throws UserError when a later row's keys differ from the first row's.
  void row(double t, const MetricMap& metrics);
  // A restart: the file starts with the rows of `earlier` (the run restarted from) up to t_restart,
  // copied as text (bitwise), and later rows follow. No-op when `earlier` does not exist.
  void continue_from(const std::filesystem::path& earlier, double t_restart);

 private:
  std::filesystem::path path_;
  bool active_;
  std::vector<std::string> keys_;
  std::vector<double> values_;
  std::optional<CsvWriter> csv_;
};

}  // namespace fsi
