#include "fsi/window_metrics_log.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "fsi/error.hpp"

namespace fsi {

void WindowMetricsLog::row(double t, const MetricMap& metrics) {
  if (!active_ || metrics.empty()) return;
  if (!csv_) {
    std::vector<std::string> columns{"t"};
    for (const auto& [k, v] : metrics) {
      keys_.push_back(k);
      columns.push_back(k);
    }
    std::filesystem::create_directories(path_.parent_path());
    csv_.emplace(path_, columns);
    values_.resize(columns.size());
  }
  if (metrics.size() != keys_.size())
    throw UserError(path_.string() + ": the window metrics changed from " + std::to_string(keys_.size()) +
                    " to " + std::to_string(metrics.size()) + " columns");
  values_[0] = t;
  std::size_t c = 1;
  for (const auto& [k, v] : metrics) {
    if (k != keys_[c - 1]) throw UserError(path_.string() + ": window metric \"" + k + "\" was not in the first row");
    values_[c++] = v;
  }
  csv_->row(values_);
}

void WindowMetricsLog::continue_from(const std::filesystem::path& earlier, double t_restart) {
  if (!active_) return;
  std::ifstream in(earlier);
  if (!in) return;
  std::string header, line, text;
  if (!std::getline(in, header)) return;
  text = header + "\n";
  while (std::getline(in, line))
    if (!line.empty() && std::strtod(line.c_str(), nullptr) <= t_restart) text += line + "\n";
  in.close();
  std::filesystem::create_directories(path_.parent_path());
  write_file_atomic(path_, text);
  std::stringstream cols(header);
  keys_.clear();
  for (std::string c; std::getline(cols, c, ',');)
    if (c != "t") keys_.push_back(c);
  values_.resize(keys_.size() + 1);
  csv_.emplace(path_, std::vector<std::string>(keys_.size() + 1), true);
}

}  // namespace fsi
