#include "fsi/window_metrics_log.hpp"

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

}  // namespace fsi
