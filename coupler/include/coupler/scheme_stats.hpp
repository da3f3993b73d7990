#pragma once
// What one coupling window reports, one row of history.csv.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "coupler/convergence.hpp"

namespace fsi::coupling {

struct ParticipantWindowStats {
  std::string name;
  double compute_seconds = 0.0;  // summed over the window's iterations
  std::int64_t substeps = 0;     // substeps of the accepted (last) iteration
  std::int64_t substeps_total = 0;  // summed over iterations
  double suggested_dt = 0.0;     // from the last iteration; 0 = no limit
  std::map<std::string, double> metrics;  // Done.metrics of the last iteration (history columns)
};

struct WindowStats {
  std::int64_t window = 0;
  double t0 = 0.0;
  double t1 = 0.0;
  int iterations = 1;
  bool converged = true;  // false only for an accepted unconverged window (continue option)
  // Residual of the last iteration per direction: worst field (largest relative residual) of
  // the data sent by first resp. second. Zero for explicit schemes and for data that are not
  // iterated on.
  ResidualNorms residual_first{};
  ResidualNorms residual_second{};
  ParticipantWindowStats first{};
  ParticipantWindowStats second{};
  double wall_seconds = 0.0;  // whole window, including exchange and waiting

  // history.csv columns and one row (numbers only; names are in the header).
  static std::vector<std::string> csv_columns();
  std::vector<double> csv_row() const;
};

}  // namespace fsi::coupling
