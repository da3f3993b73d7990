// The coupler's window loop (shared/DESIGN.md §3): phases, schemes, history, progress,
// checkpoints, restart, time breakdown and metrics.json.
#include "coupler/coupler_driver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "coupler/checkpoint_store.hpp"
#include "coupler/peer_participant.hpp"
#include "coupler/phase_plan.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/peer_link.hpp"
#include "fsi/timer.hpp"

namespace fsi::coupling {
namespace fs = std::filesystem;

namespace {

struct Side {
  std::string name;
  std::vector<fsi::FieldSpec> sends;
};

// first = coupling.first, else the participant with role fluid, else the first listed.
std::pair<Side, Side> sides(const fsi::config::Scene& scene) {
  auto parts = scene.tables("participant");
  std::string first = scene.table("coupling").string("first");
  if (first.empty()) {
    first = parts[0].string("name");
    for (const auto& p : parts)
      if (p.string("role") == "fluid") {
        first = p.string("name");
        break;
      }
  }
  Side a, b;
  for (const auto& p : parts) {
    Side s{p.string("name"), parse_field_specs(p.strings("sends"))};
    (s.name == first ? a : b) = s;
  }
  return {a, b};
}

std::string hexfloat(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

struct LoopState {
  std::int64_t window = 0;  // next window index
  double t = 0.0;           // start of the next window, s
  std::size_t phase = 0;
  double window_size = 0.0;  // next window size, s (adaptive windows change it)
};

std::string save_state(const LoopState& s, const CouplingScheme& scheme) {
  std::ostringstream o;
  o << "fsi-coupler-state v1\n" << s.window << " " << hexfloat(s.t) << " " << s.phase << " "
    << hexfloat(s.window_size) << "\n"
    << scheme.save();
  return o.str();
}

LoopState load_state(const std::string& bytes, std::string& scheme_bytes) {
  std::istringstream in(bytes);
  std::string magic, version, t_hex, w_hex;
  LoopState s;
  in >> magic >> version >> s.window >> t_hex >> s.phase >> w_hex;
  if (magic != "fsi-coupler-state" || version != "v1" || !in)
    throw UserError("checkpoint coupler state is not readable (wrong version or damaged)");
  s.t = std::strtod(t_hex.c_str(), nullptr);
  s.window_size = std::strtod(w_hex.c_str(), nullptr);
  in.get();  // the newline
  scheme_bytes.assign(std::istreambuf_iterator<char>(in), {});
  return s;
}

// Copies the rows of an earlier run's history.csv for windows before `next_window`.
void copy_history(const fs::path& from, const fs::path& to, std::int64_t next_window) {
  fsi::copy_csv_rows_before(from, to, next_window);
}

class ProgressLine {
 public:
  ProgressLine(double t_end, double interval) : t_end_(t_end), interval_(interval), start_(wall_seconds()) {}
  void update(const WindowStats& s, double t_start, bool last) {
    ++windows_;
    iterations_ += s.iterations;
    const double now = wall_seconds();
    if (!last && now - last_print_ < interval_) return;
    last_print_ = now;
    const double elapsed = now - start_;
    const double done = std::max(1e-300, s.t1 - t_start), todo = std::max(0.0, t_end_ - s.t1);
    std::printf("[coupler] t = %.6g / %.6g s  window %lld  iterations %d (mean %.2f)  %.3g windows/s  ETA %.0f s\n",
                s.t1, t_end_, static_cast<long long>(s.window), s.iterations, double(iterations_) / windows_,
                windows_ / std::max(elapsed, 1e-9), elapsed * todo / done);
    std::fflush(stdout);
  }

 private:
  double t_end_, interval_, start_, last_print_ = -1e300;
  std::int64_t windows_ = 0, iterations_ = 0;
};

struct Totals {
  double compute_first = 0, compute_second = 0, overhead = 0, loop_wall = 0;
  std::int64_t windows = 0, iterations = 0, max_iterations = 0, unconverged = 0;
  std::int64_t substeps_first = 0, substeps_second = 0;
  void add(const WindowStats& s, bool parallel) {
    compute_first += s.first.compute_seconds;
    compute_second += s.second.compute_seconds;
    const double busy = parallel ? std::max(s.first.compute_seconds, s.second.compute_seconds)
                                 : s.first.compute_seconds + s.second.compute_seconds;
    overhead += std::max(0.0, s.wall_seconds - busy);
    loop_wall += s.wall_seconds;
    ++windows;
    iterations += s.iterations;
    max_iterations = std::max<std::int64_t>(max_iterations, s.iterations);
    unconverged += s.converged ? 0 : 1;
    substeps_first += s.first.substeps;
    substeps_second += s.second.substeps;
  }
};

fsi::Check::Kind check_kind(const std::string& k) {
  if (k == "abs") return fsi::Check::Kind::AbsDiff;
  if (k == "at_most") return fsi::Check::Kind::AtMost;
  if (k == "at_least") return fsi::Check::Kind::AtLeast;
  return fsi::Check::Kind::RelDiff;
}

}  // namespace

int run_coupler(const fsi::config::Scene& scene, const fsi::ProgramArgs& args) {
  const double wall_start = wall_seconds();
  const auto run = scene.table("run");
  const auto coupling = scene.table("coupling");
  const fs::path out_dir = args.out_dir;
  const double t_end = run.real("end_time");
  const double window = coupling.real("window");
  const bool adaptive = coupling.boolean("adaptive_window");
  const auto [first_side, second_side] = sides(scene);

  fsi::TransportOptions opt;
  opt.name = "coupler";
  opt.role = "coupler";
  opt.apply_environment();
  opt.launch = fsi::parse_launch_mode(args.launch.empty() ? run.string("launch") : args.launch);
  if (opt.endpoint.empty()) opt.endpoint = "ipc://" + fs::absolute(out_dir / "control.sock").string();
  opt.peer_timeout_s = run.real("peer_timeout");
  opt.registration_timeout_s = run.real("register_timeout");
  auto transport = fsi::CouplerTransport::bootstrap(opt);
  fsi::CouplingInfo info{coupling.string("scheme"), t_end, window, {}};
  transport.register_participants({first_side.name, second_side.name}, info);
  std::printf("[coupler] %s and %s registered (%s launch); first = %s\n", first_side.name.c_str(),
              second_side.name.c_str(), fsi::to_string(transport.launch_mode()).c_str(), first_side.name.c_str());

  PeerParticipant first(transport.peer(first_side.name), first_side.sends);
  PeerParticipant second(transport.peer(second_side.name), second_side.sends);
  const std::vector<Phase> phases = make_phases(scene);
  const auto ck = scene.table("checkpoint");
  CheckpointStore store(out_dir, int(ck.integer("keep")));

  LoopState st{0, 0.0, phase_at(phases, 0.0), window};
  auto scheme = make_scheme(phases[st.phase].scheme_name, phases[st.phase].scheme, first, second);
  const fs::path history_path = out_dir / "history.csv";
  bool append_history = false;
  if (!args.restart_dir.empty()) {
    const auto choice = CheckpointStore::newest_intact(args.restart_dir);
    for (const auto& why : choice.skipped) std::printf("[coupler] --restart: skipping checkpoint %s\n", why.c_str());
    const fs::path* dir = &choice.dir;
    std::string scheme_bytes;
    st = load_state(CheckpointStore::read_coupler_state(*dir), scheme_bytes);
    scheme = make_scheme(phases[st.phase].scheme_name, phases[st.phase].scheme, first, second);
    scheme->load(scheme_bytes);
    for (PeerParticipant* p : {&first, &second}) p->link().start_restore(fs::absolute(*dir).string());
    for (PeerParticipant* p : {&first, &second}) p->link().finish();
    copy_history(fs::path(args.restart_dir) / "history.csv", history_path, st.window);
    append_history = true;
    std::printf("[coupler] restarted from %s at t = %.17g s (window %lld)\n", dir->c_str(), st.t,
                static_cast<long long>(st.window));
  }
  auto columns = WindowStats::csv_columns();
  columns.push_back("phase");
  fsi::CsvWriter history(history_path, columns, append_history);

  auto checkpoint = [&](std::int64_t last_window) {
    auto pending = store.begin(last_window);  // removed again unless committed
    for (PeerParticipant* p : {&first, &second}) p->link().start_checkpoint(std::uint64_t(last_window), fs::absolute(pending.dir()).string());
    for (PeerParticipant* p : {&first, &second}) p->link().finish();
    pending.commit(save_state(st, *scheme));
  };

  ProgressLine progress(t_end, scene.table("output").real("progress_interval"));
  Totals totals;
  const std::int64_t every = ck.integer("every");
  const double t_start = st.t;
  std::size_t phase_of_last_window = phases.size();  // none yet: a restart resends the phase settings
  const double eps = 1e-12 * std::max(1.0, t_end);
  try {
    while (st.t < t_end - eps) {
      const std::size_t ph = phase_at(phases, st.t);
      if (ph != st.phase) {
        auto next = make_scheme(phases[ph].scheme_name, phases[ph].scheme, first, second);
        next->adopt_interface(*scheme);
        scheme = std::move(next);
        st.phase = ph;
        std::printf("[coupler] t = %.6g s: phase '%s' (%s)\n", st.t, phases[ph].name.c_str(), scheme->name().c_str());
      }
      // Fixed windows end at (n + 1) * window exactly (no accumulated round-off, so a run that
      // stops early and restarts meets the same window edges as an uninterrupted one).
      double t1 = adaptive ? st.t + st.window_size : double(st.window + 1) * window;
      t1 = std::min(t1, t_end);
      if (ph + 1 < phases.size()) t1 = std::min(t1, phases[ph + 1].start);  // adaptive windows stop at phases
      if (t_end - t1 < eps) t1 = t_end;
      const double dt = t1 - st.t;
      // phase settings go with the first window of the phase (and with a restart's first one)
      const bool phase_start = st.window == 0 || ph != phase_of_last_window;
      for (PeerParticipant* p : {&first, &second}) {
        const auto it = phases[ph].settings.find(p->name());
        p->set_settings(phase_start && it != phases[ph].settings.end() ? it->second
                                                                       : std::map<std::string, std::string>{});
      }
      phase_of_last_window = ph;
      WindowStats s = scheme->run_window(st.window, st.t, t1, dt / phases[ph].substeps_first,
                                         dt / phases[ph].substeps_second);
      std::vector<double> row = s.csv_row();
      row.push_back(double(ph));
      history.row(row);
      totals.add(s, scheme->name().rfind("parallel", 0) == 0);
      if (adaptive) {
        double next = window;
        for (double sug : {s.first.suggested_dt, s.second.suggested_dt})
          if (sug > 0.0) next = std::min(next, sug);
        st.window_size = next;
      }
      st.t = t1;
      ++st.window;
      progress.update(s, t_start, st.t >= t_end - eps);
      if (every > 0 && st.window % every == 0 && st.t < t_end - eps) checkpoint(st.window - 1);
    }
    if (ck.boolean("on_stop") && st.window > 0) checkpoint(st.window - 1);
  } catch (const fsi::PeerFailure& e) {
    // a dead peer cannot be stopped: tell the survivors why, main exits without MPI_Finalize
    transport.abort_all(std::string("coupler: ") + e.what());
    throw;
  } catch (const std::exception& e) {
    // blow-up, convergence failure, bad input: stop the participants cleanly (final outputs)
    try {
      for (PeerParticipant* p : {&first, &second}) p->link().start_stop(std::string("coupler error: ") + e.what());
      for (PeerParticipant* p : {&first, &second}) p->link().finish();
    } catch (const std::exception&) {
      transport.abort_all(std::string("coupler error: ") + e.what());
    }
    throw;
  }

  std::map<std::string, double> metrics;
  for (PeerParticipant* p : {&first, &second}) p->link().start_stop("end of run");
  for (PeerParticipant* p : {&first, &second}) {
    for (const auto& [k, v] : p->link().finish().metrics) metrics[p->name() + "." + k] = v;
  }
  const double wall = wall_seconds() - wall_start;
  metrics["coupler.windows"] = double(totals.windows);
  metrics["coupler.iterations_mean"] = totals.windows ? double(totals.iterations) / double(totals.windows) : 0.0;
  metrics["coupler.iterations_max"] = double(totals.max_iterations);
  metrics["coupler.iterations_total"] = double(totals.iterations);
  metrics["coupler.unconverged_windows"] = double(totals.unconverged);
  metrics["coupler.substeps_" + first.name()] = double(totals.substeps_first);
  metrics["coupler.substeps_" + second.name()] = double(totals.substeps_second);

  std::printf("[coupler] time breakdown over %lld windows (%.3f s wall in the loop, %.3f s in all):\n"
              "  compute %-10s %9.3f s (%5.1f%%)\n  compute %-10s %9.3f s (%5.1f%%)\n"
              "  exchange + coupler %8.3f s (%5.1f%%)\n  waiting: %s %.3f s, %s %.3f s\n",
              static_cast<long long>(totals.windows), totals.loop_wall, wall, first.name().c_str(),
              totals.compute_first, 100 * totals.compute_first / std::max(totals.loop_wall, 1e-12),
              second.name().c_str(), totals.compute_second,
              100 * totals.compute_second / std::max(totals.loop_wall, 1e-12), totals.overhead,
              100 * totals.overhead / std::max(totals.loop_wall, 1e-12), first.name().c_str(),
              totals.loop_wall - totals.compute_first, second.name().c_str(), totals.loop_wall - totals.compute_second);

  const auto checks = scene.tables("verification");
  if (!checks.empty()) {
    fsi::Metrics m(run.string("name"));
    for (const auto& [k, v] : metrics) m.value(k, v);
    for (const auto& c : checks) {
      const std::string key = c.string("metric");
      const auto it = metrics.find(key);
      const double value = it == metrics.end() ? std::nan("") : it->second;
      if (it == metrics.end()) std::fprintf(stderr, "[coupler] verification: no metric '%s' was reported\n", key.c_str());
      m.add({c.string("name").empty() ? key : c.string("name"), value, c.real("reference"), c.real("tolerance"),
             check_kind(c.string("kind"))});
    }
    m.write(out_dir / "metrics.json", wall);
    for (const auto& c : m.checks())
      std::printf("[coupler] check %-28s %s: value %.6g, reference %.6g, tolerance %.3g\n", c.name.c_str(),
                  c.passed() ? "passed" : "FAILED", c.value, c.reference, c.tolerance);
    if (!m.passed()) {
      std::printf("[coupler] verification FAILED (see %s)\n", (out_dir / "metrics.json").c_str());
      return 2;
    }
  }
  return 0;
}

}  // namespace fsi::coupling
