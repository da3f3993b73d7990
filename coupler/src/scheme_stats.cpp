#include "coupler/scheme_stats.hpp"

namespace fsi::coupling {

std::vector<std::string> WindowStats::csv_columns() {
  return {"window",
          "t0",
          "t1",
          "dt",
          "iterations",
          "converged",
          "residual_abs_first",
          "residual_rel_first",
          "residual_abs_second",
          "residual_rel_second",
          "compute_s_first",
          "compute_s_second",
          "substeps_first",
          "substeps_second",
          "suggested_dt_first",
          "suggested_dt_second",
          "wall_s"};
}

std::vector<double> WindowStats::csv_row() const {
  return {double(window),
          t0,
          t1,
          t1 - t0,
          double(iterations),
          converged ? 1.0 : 0.0,
          residual_first.absolute,
          residual_first.relative,
          residual_second.absolute,
          residual_second.relative,
          first.compute_seconds,
          second.compute_seconds,
          double(first.substeps),
          double(second.substeps),
          first.suggested_dt,
          second.suggested_dt,
          wall_seconds};
}

}  // namespace fsi::coupling
