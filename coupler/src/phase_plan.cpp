#include "coupler/phase_plan.hpp"

#include <algorithm>
#include <cmath>

namespace fsi::coupling {

namespace {
const std::vector<std::string> kAccelerations = {"none", "constant", "aitken", "iqn-ils"};

void check_choice(const fsi::config::Table& t, const std::string& key, const std::vector<std::string>& valid) {
  const std::string v = t.string(key);
  if (v.empty() || std::find(valid.begin(), valid.end(), v) != valid.end()) return;
  std::string all;
  for (const auto& s : valid) all += (all.empty() ? "" : ", ") + s;
  t.fail(key, "'" + v + "' is not one of: " + all);
}
}  // namespace

std::vector<Phase> make_phases(const fsi::config::Scene& scene) {
  const auto c = scene.table("coupling");
  const auto acc = scene.table("coupling.acceleration");
  const auto conv = scene.table("coupling.convergence");
  Phase p;
  p.name = "main";
  p.scheme_name = c.string("scheme");
  p.scheme.continue_unconverged = c.boolean("continue_unconverged");
  p.scheme.accelerated_fields = c.strings("accelerated_fields");
  p.scheme.extrapolation = int(c.integer("extrapolation"));
  p.scheme.blowup_limit = c.real("blowup_limit");
  p.scheme.blowup_growth = c.real("blowup_growth");
  p.scheme.acceleration.method = acc.string("method");
  p.scheme.acceleration.relaxation = acc.real("relaxation");
  p.scheme.acceleration.reuse_windows = int(acc.integer("reuse_windows"));
  p.scheme.acceleration.filter_limit = acc.real("filter_limit");
  p.scheme.acceleration.max_columns = int(acc.integer("max_columns"));
  p.scheme.convergence.absolute_limit = conv.real("absolute");
  p.scheme.convergence.relative_limit = conv.real("relative");
  p.scheme.convergence.min_iterations = int(conv.integer("min_iterations"));
  p.scheme.convergence.max_iterations = int(conv.integer("max_iterations"));
  if (p.scheme.convergence.absolute_limit <= 0.0 && p.scheme.convergence.relative_limit <= 0.0)
    conv.fail("relative", "set coupling.convergence.absolute or .relative > 0");
  if (p.scheme.convergence.min_iterations > p.scheme.convergence.max_iterations)
    conv.fail("min_iterations", "must not exceed max_iterations");
  p.substeps_first = int(c.integer("substeps_first"));
  p.substeps_second = int(c.integer("substeps_second"));
  std::vector<Phase> phases{p};
  for (const auto& s : scene.tables("schedule")) {
    check_choice(s, "scheme", scheme_names());
    check_choice(s, "acceleration", kAccelerations);
    Phase next = phases.back();
    next.start = s.real("start");
    const double n = next.start / c.real("window");
    if (!c.boolean("adaptive_window") && std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n))
      s.fail("start", "phases start on a window edge: make it a multiple of coupling.window");
    if (next.start <= phases.back().start && !(phases.size() == 1 && next.start == 0.0))
      s.fail("start", "phase starts must increase");
    next.name = s.string("name").empty() ? "phase " + std::to_string(phases.size()) : s.string("name");
    if (!s.string("scheme").empty()) next.scheme_name = s.string("scheme");
    if (!s.string("acceleration").empty()) next.scheme.acceleration.method = s.string("acceleration");
    if (s.integer("substeps_first") > 0) next.substeps_first = int(s.integer("substeps_first"));
    if (s.integer("substeps_second") > 0) next.substeps_second = int(s.integer("substeps_second"));
    next.steady = {};
    next.source = s;
    const std::string steady = s.string("steady_metric");
    if (!steady.empty()) {
      const auto dot = steady.find('.');
      bool known = false;
      for (const auto& part : scene.tables("participant")) known |= dot != std::string::npos && part.string("name") == steady.substr(0, dot);
      if (!known || dot + 1 >= steady.size())
        s.fail("steady_metric", "'" + steady + "' must be \"participant.key\" with a [[participant]] name (a history.csv column)");
      if (!(s.real("steady_span") > 0.0)) s.fail("steady_span", "set steady_span > 0 (s) with steady_metric");
      next.steady = {steady.substr(0, dot), steady.substr(dot + 1), s.real("steady_tolerance"), s.real("steady_span")};
    }
    next.settings.clear();
    for (const auto& entry : s.strings("settings")) {
      const auto dot = entry.find('.'), eq = entry.find('=');
      if (dot == std::string::npos || eq == std::string::npos || dot == 0 || eq < dot + 2)
        s.fail("settings", "entry '" + entry + "' must be \"participant.key=value\"");
      next.settings[entry.substr(0, dot)][entry.substr(dot + 1, eq - dot - 1)] = entry.substr(eq + 1);
    }
    if (next.start == 0.0) phases.back() = next;  // a phase at t = 0 replaces [coupling]'s
    else phases.push_back(next);
  }
  return phases;
}

double bring_forward(std::vector<Phase>& phases, std::size_t p, double t, double& t_end, double window, bool adaptive) {
  if (p + 1 >= phases.size()) {
    const double saved = t_end - t;
    t_end = t;
    return saved;
  }
  const double saved = phases[p + 1].start - t;
  if (saved <= 0.0) return 0.0;
  if (adaptive) {
    for (std::size_t q = p + 1; q < phases.size(); ++q) phases[q].start -= saved;
    phases[p + 1].start = t;
    t_end -= saved;
    return saved;
  }
  // Fixed windows end at n * window exactly: keep every start and an aligned end on such edges.
  const auto edge = [window](double s) { return std::llround(s / window); };
  const long long shift = edge(phases[p + 1].start) - edge(t);
  for (std::size_t q = p + 1; q < phases.size(); ++q) phases[q].start = double(edge(phases[q].start) - shift) * window;
  const double n_end = t_end / window;
  const bool aligned = std::abs(n_end - std::round(n_end)) <= 1e-9 * std::max(1.0, n_end);
  t_end = aligned ? double(edge(t_end) - shift) * window : t_end - double(shift) * window;
  return double(shift) * window;
}

std::size_t phase_at(const std::vector<Phase>& phases, double t) {
  std::size_t i = 0;
  const double eps = 1e-12 * std::max(1.0, std::abs(t));
  while (i + 1 < phases.size() && phases[i + 1].start <= t + eps) ++i;
  return i;
}

}  // namespace fsi::coupling
