// The coupler's window loop (shared/DESIGN.md §3): phases, schemes, history, progress,
// checkpoints, restart, time breakdown and metrics.json.
#include "coupler/coupler_driver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "coupler/checkpoint_store.hpp"
#include "coupler/peer_participant.hpp"
#include "coupler/phase_plan.hpp"
#include "coupler/steady_watch.hpp"
#include "fsi/error.hpp"
#include "fsi/exit_status.hpp"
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
  std::vector<std::pair<std::size_t, double>> steady_ends;  // (phase, t): phases ended steady
  std::size_t watched_phase = ~std::size_t(0);             // the phase `steady` watches
};

// v2 adds the steady-phase ends and the watched metric's recent values (v1 still reads).
std::string save_state(const LoopState& s, const SteadyWatch& steady, const CouplingScheme& scheme) {
  std::ostringstream o;
  o << "fsi-coupler-state v2\n" << s.window << " " << hexfloat(s.t) << " " << s.phase << " "
    << hexfloat(s.window_size) << "\n"
    << s.steady_ends.size();
  for (const auto& [p, t] : s.steady_ends) o << " " << p << " " << hexfloat(t);
  o << " " << static_cast<long long>(s.watched_phase == ~std::size_t(0) ? -1 : std::int64_t(s.watched_phase)) << " "
    << steady.save() << "\n"
    << scheme.save();
  return o.str();
}

LoopState load_state(const std::string& bytes, SteadyWatch& steady, std::string& scheme_bytes) {
  std::istringstream in(bytes);
  std::string magic, version, t_hex, w_hex;
  LoopState s;
  in >> magic >> version >> s.window >> t_hex >> s.phase >> w_hex;
  if (magic != "fsi-coupler-state" || (version != "v1" && version != "v2") || !in)
    throw UserError("checkpoint coupler state is not readable (wrong version or damaged)");
  s.t = std::strtod(t_hex.c_str(), nullptr);
  s.window_size = std::strtod(w_hex.c_str(), nullptr);
  in.get();  // the newline
  if (version == "v2") {
    std::size_t n = 0;
    in >> n;
    for (std::size_t k = 0; k < n && in; ++k) {
      std::size_t p = 0;
      std::string t;
      in >> p >> t;
      s.steady_ends.emplace_back(p, std::strtod(t.c_str(), nullptr));
    }
    long long watched = -1;
    in >> watched;
    std::string line;
    std::getline(in >> std::ws, line);
    if (!in) throw UserError("checkpoint coupler state is not readable (damaged steady-phase record)");
    s.watched_phase = watched < 0 ? ~std::size_t(0) : std::size_t(watched);
    steady.load(line);
  }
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
  void set_end(double t_end) { t_end_ = t_end; }  // a steady phase end brought it forward
  // The rate and ETA follow the recent windows (an exponential average over the print
  // intervals): phases differ in cost (a rigid phase is ~10x cheaper than a fracture phase), so
  // the run's mean rate would promise too early an end.
  void update(const WindowStats& s, double t_start, bool last) {
    ++windows_;
    iterations_ += s.iterations;
    const double now = wall_seconds();
    if (!last && now - last_print_ < interval_) return;
    if (last_print_ < -1e299) {  // first print: the run so far
      mark_wall_ = start_, mark_t_ = t_start, mark_windows_ = 0;
    }
    const double dw = now - mark_wall_, dt = std::max(1e-300, s.t1 - mark_t_);
    const double wall_per_sim = dw / dt, windows_per_s = double(windows_ - mark_windows_) / std::max(dw, 1e-9);
    recent_wall_per_sim_ = recent_wall_per_sim_ < 0.0 ? wall_per_sim : 0.5 * recent_wall_per_sim_ + 0.5 * wall_per_sim;
    recent_windows_per_s_ = recent_windows_per_s_ < 0.0 ? windows_per_s : 0.5 * recent_windows_per_s_ + 0.5 * windows_per_s;
    last_print_ = now;
    mark_wall_ = now, mark_t_ = s.t1, mark_windows_ = windows_;
    const double todo = std::max(0.0, t_end_ - s.t1);
    std::printf("[coupler] t = %.6g / %.6g s  window %lld  iterations %d (mean %.2f)  %.3g windows/s  ETA %.0f s\n",
                s.t1, t_end_, static_cast<long long>(s.window), s.iterations, double(iterations_) / windows_,
                recent_windows_per_s_, recent_wall_per_sim_ * todo);
    std::fflush(stdout);
  }

 private:
  double t_end_, interval_, start_, last_print_ = -1e300;
  double mark_wall_ = 0.0, mark_t_ = 0.0;  // wall time and simulated time at the last print
  std::int64_t mark_windows_ = 0;
  double recent_wall_per_sim_ = -1.0, recent_windows_per_s_ = -1.0;  // averages (s per s, 1/s)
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

// The coupler's run: the window loop of shared/DESIGN.md §3 in small named steps.
class CouplerRun {
 public:
  CouplerRun(const fsi::config::Scene& scene, const fsi::ProgramArgs& args)
      : scene_(scene),
        args_(args),
        out_dir_(args.out_dir),
        t_end_(scene.table("run").real("end_time")),
        window_(scene.table("coupling").real("window")),
        adaptive_(scene.table("coupling").boolean("adaptive_window")),
        eps_(1e-12 * std::max(1.0, t_end_)),
        sides_(sides(scene)),
        phases_(make_phases(scene)),
        store_(out_dir_, int(scene.table("checkpoint").integer("keep"))),
        checkpoint_every_(scene.table("checkpoint").integer("every")),
        checkpoint_on_stop_(scene.table("checkpoint").boolean("on_stop")),
        progress_(t_end_, scene.table("output").real("progress_interval")) {}

  int run() {
    connect();
    start_or_restart();
    try {
      while (more_windows()) {
        const PlannedWindow w = next_window();
        enter_phase(w.phase);
        const WindowStats s = run_window(w);
        record(w, s);
        end_phase_if_steady(w, s);
        checkpoint_if_due();
      }
      if (checkpoint_on_stop_ && st_.window > 0) checkpoint();
    } catch (const fsi::PeerFailure& e) {
      // a dead peer cannot be stopped: tell the survivors why, main exits without MPI_Finalize
      transport_->abort_all(std::string("coupler: ") + e.what());
      throw;
    } catch (const std::exception& e) {
      stop_after_error(e);
      throw;
    }
    const std::map<std::string, double> metrics = stop();
    print_time_breakdown();
    return verify(metrics);
  }

 private:
  struct PlannedWindow {
    double t0 = 0.0, t1 = 0.0;  // s
    std::size_t phase = 0;
  };

  // Transport, registration, one PeerParticipant per side.
  void connect() {
    const auto run = scene_.table("run");
    fsi::TransportOptions opt;
    opt.name = "coupler";
    opt.role = "coupler";
    opt.apply_environment();
    opt.launch = fsi::parse_launch_mode(args_.launch.empty() ? run.string("launch") : args_.launch);
    if (opt.endpoint.empty()) opt.endpoint = "ipc://" + fs::absolute(out_dir_ / "control.sock").string();
    opt.peer_timeout_s = run.real("peer_timeout");
    opt.registration_timeout_s = run.real("register_timeout");
    transport_.emplace(fsi::CouplerTransport::bootstrap(opt));
    const auto& [a, b] = sides_;
    fsi::CouplingInfo info{scene_.table("coupling").string("scheme"), t_end_, window_, {}};
    transport_->register_participants({a.name, b.name}, info);
    std::printf("[coupler] %s and %s registered (%s launch); first = %s\n", a.name.c_str(), b.name.c_str(),
                fsi::to_string(transport_->launch_mode()).c_str(), a.name.c_str());
    const bool always_send = !scene_.table("coupling").boolean("skip_unchanged");
    first_.emplace(transport_->peer(a.name), a.sends, always_send);
    second_.emplace(transport_->peer(b.name), b.sends, always_send);
  }

  // The first phase's scheme from t = 0, or the last complete checkpoint of --restart.
  void start_or_restart() {
    st_ = LoopState{0, 0.0, phase_at(phases_, 0.0), window_, {}, ~std::size_t(0)};
    scheme_ = make_phase_scheme(st_.phase);
    const fs::path history_path = out_dir_ / "history.csv";
    bool append_history = false;
    if (!args_.restart_dir.empty()) {
      const auto choice = CheckpointStore::newest_intact(args_.restart_dir);
      for (const auto& why : choice.skipped) std::printf("[coupler] --restart: skipping checkpoint %s\n", why.c_str());
      const fs::path* dir = &choice.dir;
      std::string scheme_bytes;
      st_ = load_state(CheckpointStore::read_coupler_state(*dir), steady_, scheme_bytes);
      for (const auto& [p, t] : st_.steady_ends) bring_forward(phases_, p, t, t_end_, window_, adaptive_);
      progress_.set_end(t_end_);
      scheme_ = make_phase_scheme(st_.phase);
      scheme_->load(scheme_bytes);
      for (PeerParticipant* p : peers()) p->link().start_restore(fs::absolute(*dir).string());
      for (PeerParticipant* p : peers()) p->link().finish();
      copy_history(fs::path(args_.restart_dir) / "history.csv", history_path, st_.window);
      append_history = true;
      std::printf("[coupler] restarted from %s at t = %.17g s (window %lld)\n", dir->c_str(), st_.t,
                  static_cast<long long>(st_.window));
    }
    history_path_ = history_path;
    append_history_ = append_history;
    t_start_ = st_.t;
  }

  bool more_windows() const { return st_.t < t_end_ - eps_; }

  // The next window's edges: fixed windows end at (n + 1) * window exactly (no accumulated
  // round-off, so a run that stops early and restarts meets the same window edges as an
  // uninterrupted one); adaptive ones stop at phase starts; none ends past end_time.
  PlannedWindow next_window() const {
    PlannedWindow w;
    w.phase = phase_at(phases_, st_.t);
    w.t0 = st_.t;
    double t1 = adaptive_ ? st_.t + st_.window_size : double(st_.window + 1) * window_;
    t1 = std::min(t1, t_end_);
    if (w.phase + 1 < phases_.size()) t1 = std::min(t1, phases_[w.phase + 1].start);
    if (t_end_ - t1 < eps_) t1 = t_end_;
    w.t1 = t1;
    return w;
  }

  // A new phase takes over the interface values with its own scheme; its settings go with its
  // first window (and with a restart's first one).
  void enter_phase(std::size_t ph) {
    if (ph != st_.phase) {
      auto next = make_phase_scheme(ph);
      next->adopt_interface(*scheme_);
      scheme_ = std::move(next);
      st_.phase = ph;
      std::printf("[coupler] t = %.6g s: phase '%s' (%s)\n", st_.t, phases_[ph].name.c_str(), scheme_->name().c_str());
    }
    const bool phase_start = st_.window == 0 || ph != phase_of_last_window_;
    for (PeerParticipant* p : peers()) {
      const auto it = phases_[ph].settings.find(p->name());
      p->set_settings(phase_start && it != phases_[ph].settings.end() ? it->second
                                                                      : std::map<std::string, std::string>{});
    }
    phase_of_last_window_ = ph;
  }

  WindowStats run_window(const PlannedWindow& w) {
    const double dt = w.t1 - w.t0;
    const Phase& ph = phases_[w.phase];
    return scheme_->run_window(st_.window, w.t0, w.t1, dt / ph.substeps_first, dt / ph.substeps_second);
  }

  // history.csv's columns: the window statistics, the phase, then every participant's window
  // metrics of the first window as NAME.key (a key that appears only later is not recorded).
  void open_history(const WindowStats& s) {
    auto columns = WindowStats::csv_columns();
    columns.push_back("phase");
    for (int k = 0; k < 2; ++k)
      for (const auto& [key, v] : (k == 0 ? s.first : s.second).metrics) {
        (void)v;
        metric_columns_.emplace_back(k, key);
        columns.push_back((k == 0 ? s.first : s.second).name + "." + key);
      }
    history_.emplace(history_path_, columns, append_history_);
  }

  // history.csv, totals, the next window's size, progress.
  void record(const PlannedWindow& w, const WindowStats& s) {
    if (!history_) open_history(s);
    std::vector<double> row = s.csv_row();
    row.push_back(double(w.phase));
    for (const auto& [stats, key] : metric_columns_) {
      const auto& m = (stats == 0 ? s.first : s.second).metrics;
      const auto it = m.find(key);
      row.push_back(it == m.end() ? std::nan("") : it->second);
    }
    history_->row(row);
    totals_.add(s, scheme_->name().rfind("parallel", 0) == 0);
    if (adaptive_) {
      double next = window_;
      for (double sug : {s.first.suggested_dt, s.second.suggested_dt})
        if (sug > 0.0) next = std::min(next, sug);
      st_.window_size = next;
    }
    st_.t = w.t1;
    ++st_.window;
    progress_.update(s, t_start_, !more_windows());
  }

  // A phase with steady_metric ends at the first window edge where the metric's range over the
  // last steady_span is at most steady_tolerance times its value: the next phase starts now,
  // every later one and the run's end move forward by the time saved.
  void end_phase_if_steady(const PlannedWindow& w, const WindowStats& s) {
    const Phase& ph = phases_[w.phase];
    if (ph.steady.participant.empty()) return;
    if (st_.watched_phase != w.phase) {
      st_.watched_phase = w.phase;
      const double windows = adaptive_ ? 64.0 : std::ceil(ph.steady.span / window_);
      steady_.reset(std::size_t(windows) + 2);
    }
    const auto& metrics = ph.steady.participant == first_->name() ? s.first.metrics : s.second.metrics;
    const auto it = metrics.find(ph.steady.key);
    if (it == metrics.end())
      ph.source->fail("steady_metric", "'" + ph.steady.participant + "." + ph.steady.key + "' is not a window metric of " +
                                           ph.steady.participant + " (history.csv's columns are)");
    if (!steady_.add(st_.t, it->second, ph.steady.span, ph.steady.tolerance, eps_)) return;
    const std::string next = w.phase + 1 < phases_.size() ? "'" + phases_[w.phase + 1].name + "' starts now" : "the run ends";
    const double saved = bring_forward(phases_, w.phase, st_.t, t_end_, window_, adaptive_);
    st_.steady_ends.emplace_back(w.phase, st_.t);
    progress_.set_end(t_end_);
    std::printf("[coupler] t = %.6g s: phase '%s' is steady (%s.%s varied by %.3g <= %.3g over %.6g s): %s, %.6g s "
                "early; the run ends at t = %.6g s\n",
                st_.t, ph.name.c_str(), ph.steady.participant.c_str(), ph.steady.key.c_str(), steady_.last_change(),
                ph.steady.tolerance, ph.steady.span, next.c_str(), saved, t_end_);
    std::fflush(stdout);
  }

  void checkpoint_if_due() {
    if (checkpoint_every_ > 0 && st_.window % checkpoint_every_ == 0 && more_windows()) checkpoint();
  }

  // Every participant writes its files into the partial directory, then the coupler its state.
  void checkpoint() {
    const std::int64_t last_window = st_.window - 1;
    auto pending = store_.begin(last_window);  // removed again unless committed
    for (PeerParticipant* p : peers())
      p->link().start_checkpoint(std::uint64_t(last_window), fs::absolute(pending.dir()).string());
    // Every participant's answer before a failure unwinds: the partial directory is removed
    // only once nobody writes into it any more (a partner still writing left files behind).
    std::exception_ptr failure;
    for (PeerParticipant* p : peers()) {
      try {
        p->link().finish();
      } catch (...) {
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
    pending.commit(save_state(st_, steady_, *scheme_));
  }

  // Blow-up, convergence failure, bad input: stop the participants cleanly (final outputs).
  void stop_after_error(const std::exception& e) {
    try {
      for (PeerParticipant* p : peers()) p->link().start_stop(std::string("coupler error: ") + e.what());
      for (PeerParticipant* p : peers()) p->link().finish();
    } catch (const std::exception&) {
      transport_->abort_all(std::string("coupler error: ") + e.what());
    }
  }

  // Stop at the end of the run: the participants' metrics (NAME.key) and the coupler's.
  std::map<std::string, double> stop() {
    std::map<std::string, double> metrics;
    for (PeerParticipant* p : peers()) p->link().start_stop("end of run");
    for (PeerParticipant* p : peers())
      for (const auto& [k, v] : p->link().finish().metrics) metrics[p->name() + "." + k] = v;
    const Totals& t = totals_;
    metrics["coupler.windows"] = double(t.windows);
    metrics["coupler.iterations_mean"] = t.windows ? double(t.iterations) / double(t.windows) : 0.0;
    metrics["coupler.iterations_max"] = double(t.max_iterations);
    metrics["coupler.iterations_total"] = double(t.iterations);
    metrics["coupler.unconverged_windows"] = double(t.unconverged);
    metrics["coupler.substeps_" + first_->name()] = double(t.substeps_first);
    metrics["coupler.substeps_" + second_->name()] = double(t.substeps_second);
    const fsi::ExchangeCounts x = exchange_counts();
    metrics["coupler.exchange_bytes"] = double(x.bytes_moved);
    metrics["coupler.exchange_bytes_skipped"] = double(x.bytes_skipped);
    metrics["coupler.exchange_transfers_skipped"] = double(x.transfers_skipped);
    return metrics;
  }

  void print_time_breakdown() const {
    const Totals& t = totals_;
    const double wall = wall_seconds() - wall_start_;
    const double loop = std::max(t.loop_wall, 1e-12);
    std::printf("[coupler] time breakdown over %lld windows (%.3f s wall in the loop, %.3f s in all):\n"
                "  compute %-10s %9.3f s (%5.1f%%)\n  compute %-10s %9.3f s (%5.1f%%)\n"
                "  exchange + coupler %8.3f s (%5.1f%%)\n  waiting: %s %.3f s, %s %.3f s\n",
                static_cast<long long>(t.windows), t.loop_wall, wall, first_->name().c_str(), t.compute_first,
                100 * t.compute_first / loop, second_->name().c_str(), t.compute_second,
                100 * t.compute_second / loop, t.overhead, 100 * t.overhead / loop, first_->name().c_str(),
                t.loop_wall - t.compute_first, second_->name().c_str(), t.loop_wall - t.compute_second);
    const fsi::ExchangeCounts x = exchange_counts();
    std::printf("  interface data: %.3f MB over MPI, %.3f MB not resent (unchanged, %llu transfers)\n",
                1e-6 * double(x.bytes_moved), 1e-6 * double(x.bytes_skipped),
                static_cast<unsigned long long>(x.transfers_skipped));
  }

  // Both links' interface bytes, both directions (coupling.skip_unchanged).
  fsi::ExchangeCounts exchange_counts() const {
    fsi::ExchangeCounts sum;
    for (const auto* p : {&*first_, &*second_}) {
      const fsi::ExchangeCounts& c = p->link().exchange_counts();
      sum.bytes_moved += c.bytes_moved;
      sum.bytes_skipped += c.bytes_skipped;
      sum.transfers_skipped += c.transfers_skipped;
    }
    return sum;
  }

  // metrics.json with the scene's [[verification]] checks; the verification-failed status when
  // one fails.
  int verify(const std::map<std::string, double>& metrics) const {
    const auto checks = scene_.tables("verification");
    if (checks.empty()) return exit_code(ExitStatus::Ok);
    fsi::Metrics m(scene_.table("run").string("name"));
    for (const auto& [k, v] : metrics) m.value(k, v);
    for (const auto& c : checks) {
      const std::string key = c.string("metric");
      const auto it = metrics.find(key);
      const double value = it == metrics.end() ? std::nan("") : it->second;
      if (it == metrics.end()) std::fprintf(stderr, "[coupler] verification: no metric '%s' was reported\n", key.c_str());
      m.add({c.string("name").empty() ? key : c.string("name"), value, c.real("reference"), c.real("tolerance"),
             check_kind(c.string("kind"))});
    }
    m.write(out_dir_ / "metrics.json", wall_seconds() - wall_start_);
    for (const auto& c : m.checks())
      std::printf("[coupler] check %-28s %s: value %.6g, reference %.6g, tolerance %.3g\n", c.name.c_str(),
                  c.passed() ? "passed" : "FAILED", c.value, c.reference, c.tolerance);
    if (m.passed()) return exit_code(ExitStatus::Ok);
    std::printf("[coupler] verification FAILED (see %s)\n", (out_dir_ / "metrics.json").c_str());
    return exit_code(ExitStatus::VerificationFailed);
  }

  std::unique_ptr<CouplingScheme> make_phase_scheme(std::size_t ph) {
    return make_scheme(phases_[ph].scheme_name, phases_[ph].scheme, *first_, *second_);
  }
  std::array<PeerParticipant*, 2> peers() { return {&*first_, &*second_}; }

  const fsi::config::Scene& scene_;
  const fsi::ProgramArgs& args_;
  const double wall_start_ = wall_seconds();
  const fs::path out_dir_;
  double t_end_;         // s (a steady phase end brings it forward)
  const double window_;  // s
  const bool adaptive_;
  const double eps_;  // s, tolerance on time comparisons
  const std::pair<Side, Side> sides_;
  std::vector<Phase> phases_;  // (a steady phase end moves the later starts)
  SteadyWatch steady_;          // the metric of a phase with steady_metric
  const CheckpointStore store_;
  const std::int64_t checkpoint_every_;
  const bool checkpoint_on_stop_;
  std::optional<fsi::CouplerTransport> transport_;
  std::optional<PeerParticipant> first_, second_;
  std::unique_ptr<CouplingScheme> scheme_;
  std::optional<fsi::CsvWriter> history_;  // opened at the first window (its metric columns)
  fs::path history_path_;
  bool append_history_ = false;
  std::vector<std::pair<int, std::string>> metric_columns_;  // (0 first / 1 second, key)
  LoopState st_;
  double t_start_ = 0.0;                      // s, where this run (or restart) began
  std::size_t phase_of_last_window_ = ~std::size_t(0);  // none yet: a restart resends the settings
  ProgressLine progress_;
  Totals totals_;
};

}  // namespace

int run_coupler(const fsi::config::Scene& scene, const fsi::ProgramArgs& args) {
  CouplerRun run(scene, args);
  return run.run();
}

}  // namespace fsi::coupling
