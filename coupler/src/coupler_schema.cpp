#include "coupler/coupler_schema.hpp"

#include "coupler/scheme.hpp"

namespace fsi::coupling {

using fsi::config::Type;

const fsi::config::Schema& coupler_schema() {
  static const fsi::config::Schema schema = {
      {"coupling",
       "How the participants are coupled: scheme, window, sub-cycling (shared/DESIGN.md §3).",
       {
           {"scheme", Type::String, "\"serial-implicit\"", "", "Coupling scheme.", {}, {}, scheme_names()},
           {"window", Type::Real, "", "s", "Coupling window size (one fluid step).", 0.0, {}, {}, true},
           {"adaptive_window", Type::Bool, "false", "",
            "Shrink the window to the smallest step the participants suggest (never above `window`)."},
           {"first", Type::String, "\"\"", "",
            "Participant that advances first in serial schemes (receives positions, sends forces); "
            "default: the one with role fluid."},
           {"substeps_first", Type::Int, "1", "", "Substeps of the first participant per window.", 1.0},
           {"substeps_second", Type::Int, "1", "", "Substeps of the second participant per window.", 1.0},
           {"accelerated_fields", Type::StringList, "[]", "",
            "Implicit schemes iterate on these fields only (others, e.g. normals and areas, pass "
            "through); [] = all fields."},
           {"extrapolation", Type::Int, "0", "",
            "Initial guess of an implicit window: 0 = last value, 1 = linear extrapolation from the "
            "last two windows.", 0.0, 1.0},
           {"skip_unchanged", Type::Bool, "true", "",
            "Interface arrays equal (bitwise) to the last ones sent on a link are not sent again: the "
            "receiver reuses its copy (e.g. a frozen solid's markers in a rigid phase). false = send "
            "every window."},
           {"continue_unconverged", Type::Bool, "false", "",
            "Accept a window that misses max_iterations (flagged in history.csv) instead of failing."},
           {"blowup_limit", Type::Real, "1e12", "", "|interface value| above this is a blow-up.", 0.0, {}, {},
            true},
           {"blowup_growth", Type::Real, "1e6", "",
            "Blow-up when |value| exceeds this factor times its first nonzero magnitude (0 = off).", 0.0},
       }},
      {"coupling.acceleration",
       "Acceleration of implicit iterations.",
       {
           {"method", Type::String, "\"iqn-ils\"", "", "Acceleration method.", {}, {},
            {"none", "constant", "aitken", "iqn-ils"}},
           {"relaxation", Type::Real, "0.5", "", "Constant factor / first-iteration factor.", 0.0, 1.0, {},
            true},
           {"reuse_windows", Type::Int, "8", "", "IQN-ILS: previous windows whose columns are reused.", 0.0},
           {"filter_limit", Type::Real, "1e-8", "", "IQN-ILS: QR filter threshold (relative).", 0.0},
           {"max_columns", Type::Int, "100", "", "IQN-ILS: most columns kept.", 1.0},
       }},
      {"coupling.convergence",
       "When an implicit window is converged (RMS residual of each exchanged field).",
       {
           {"absolute", Type::Real, "0.0", "", "Absolute residual limit (field unit; 0 = unused).", 0.0},
           {"relative", Type::Real, "1e-8", "", "Relative residual limit (0 = unused).", 0.0},
           {"min_iterations", Type::Int, "1", "", "Fewest iterations per window.", 1.0},
           {"max_iterations", Type::Int, "50", "", "Most iterations per window.", 1.0},
       }},
      {"schedule",
       "Phases ([[schedule]]): from `start` on, switch scheme, acceleration or substeps. Keys left "
       "empty/0 keep the previous phase's value.",
       {
           {"start", Type::Real, "", "s", "Phase start time.", 0.0},
           {"name", Type::String, "\"\"", "", "Phase name (logs, history.csv)."},
           {"scheme", Type::String, "\"\"", "", "Scheme from this phase on (empty = unchanged)."},
           {"acceleration", Type::String, "\"\"", "", "Acceleration method (empty = unchanged)."},
           {"substeps_first", Type::Int, "0", "", "Substeps of the first participant (0 = unchanged).", 0.0},
           {"substeps_second", Type::Int, "0", "", "Substeps of the second participant (0 = unchanged).", 0.0},
           {"settings", Type::StringList, "[]", "",
            "Participant settings switched at the phase start, as \"participant.key=value\" (e.g. "
            "\"solid.breaking=true\"); each participant documents the keys it accepts."},
           {"steady_metric", Type::String, "\"\"", "",
            "End this phase before the next start once this window metric (\"participant.key\", a "
            "history.csv column, e.g. \"fluid.permeability\") is steady; every later phase and "
            "run.end_time move forward by the time saved (empty = the phase runs to the next start)."},
           {"steady_tolerance", Type::Real, "1e-4", "",
            "Steady: at a window end, max - min of the metric over the last steady_span <= "
            "steady_tolerance |m(t)|.", 0.0, {}, {}, true},
           {"steady_span", Type::Real, "0.0", "s", "Span of the steady test (> 0 with steady_metric).", 0.0},
       },
       true},
      {"verification",
       "Checks written to metrics.json ([[verification]]): a metric reported by a participant at the "
       "end (\"NAME.metric\") or by the coupler (\"coupler.iterations_mean\", \"coupler.windows\", ...).",
       {
           {"metric", Type::String, "", "", "Metric name: participant.metric or coupler.metric."},
           {"reference", Type::Real, "", "", "Reference value."},
           {"tolerance", Type::Real, "0.0", "", "Tolerance (abs: absolute, rel: relative).", 0.0},
           {"kind", Type::String, "\"rel\"", "", "Comparison.", {}, {}, {"abs", "rel", "at_most", "at_least"}},
           {"name", Type::String, "\"\"", "", "Check name in metrics.json (default: the metric)."},
       },
       true},
  };
  return schema;
}

}  // namespace fsi::coupling
