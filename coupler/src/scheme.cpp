// CouplingScheme: the bookkeeping shared by all schemes (initial exchange, window requests,
// blow-up detection, statistics, checkpoints) and the factory.
#include "coupler/scheme.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fsi/error.hpp"
#include "fsi/timer.hpp"
#include "scheme_bytes.hpp"
#include "scheme_kinds.hpp"

namespace fsi::coupling {
namespace {
constexpr const char* kMagic = "fsi-coupling-state-v1";

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace

const std::vector<std::string>& scheme_names() {
  static const std::vector<std::string> names = {"serial-explicit", "parallel-explicit",
                                                 "serial-implicit", "parallel-implicit"};
  return names;
}

std::unique_ptr<CouplingScheme> make_scheme(const std::string& name, const SchemeSettings& settings,
                                            Participant& first, Participant& second) {
  if (name == "serial-explicit") return make_explicit_scheme(true, settings, first, second);
  if (name == "parallel-explicit") return make_explicit_scheme(false, settings, first, second);
  if (name == "serial-implicit") return make_implicit_scheme(true, settings, first, second);
  if (name == "parallel-implicit") return make_implicit_scheme(false, settings, first, second);
  throw UserError("unknown coupling scheme '" + name +
                  "': use one of serial-explicit, parallel-explicit, serial-implicit, "
                  "parallel-implicit");
}

CouplingScheme::CouplingScheme(const SchemeSettings& settings, Participant& first,
                               Participant& second)
    : settings_(settings), first_(first), second_(second) {
  if (!(settings.blowup_limit > 0.0))
    throw UserError("coupling.blowup_limit must be > 0 (got " + fmt(settings.blowup_limit) + ")");
  if (settings.blowup_growth < 0.0)
    throw UserError("coupling.blowup_growth must be >= 0 (0 = off), got " +
                    fmt(settings.blowup_growth));
}

void CouplingScheme::initialize(double t_start) {
  // Zero-length requests: second's initial data, first's answer to it, second records that.
  fsi::AdvanceCommand request;
  request.t0 = request.t1 = t_start;
  InterfaceData none;
  none.time = t_start;
  ParticipantWindowStats ignored;
  start(second_, request, none);
  finish(second_, last_second_, ignored, request, Sender::Second);
  start(first_, request, last_second_);
  finish(first_, last_first_, ignored, request, Sender::First);
  start(second_, request, last_first_);
  finish(second_, last_second_, ignored, request, Sender::Second);
  initialized_ = true;
}

WindowStats CouplingScheme::run_window(std::int64_t window, double t0, double t1,
                                       double max_dt_first, double max_dt_second) {
  if (!(t1 > t0) || !std::isfinite(t1 - t0))
    throw UserError("coupling window " + std::to_string(window) + " has t1 = " + fmt(t1) +
                    " <= t0 = " + fmt(t0) + ": the window size must be > 0");
  if (max_dt_first < 0.0 || max_dt_second < 0.0)
    throw UserError("the largest substep of a participant must be >= 0 (0 = one per window)");
  if (!initialized_) initialize(t0);
  Stopwatch wall;
  wall.start();
  WindowStats stats;
  stats.window = window;
  stats.t0 = t0;
  stats.t1 = t1;
  stats.first.name = first_.name();
  stats.second.name = second_.name();
  const double span = t1 - t0;
  const auto request = [&](double max_dt) {
    fsi::AdvanceCommand r;
    r.window = std::uint64_t(window);
    r.t0 = t0;
    r.t1 = t1;
    r.max_dt = max_dt > 0.0 ? std::min(max_dt, span) : span;
    r.implicit = implicit();
    return r;
  };
  const fsi::AdvanceCommand r1 = request(max_dt_first), r2 = request(max_dt_second);
  advance(r1, r2, stats);
  // The reference magnitude of a field is fixed once a window has seen it nonzero.
  for (auto* refs : {&blowup_reference_first_, &blowup_reference_second_})
    for (auto& r : *refs)
      if (r.magnitude > 0.0) r.open = 0;
  wall.stop();
  stats.wall_seconds = wall.seconds();
  return stats;
}

std::vector<WindowStats> CouplingScheme::run_to(double t_start, double t_end, double dt,
                                                int substeps_first, int substeps_second) {
  if (!(dt > 0.0)) throw UserError("run_to: window size must be > 0");
  std::vector<WindowStats> all;
  const auto n = std::int64_t(std::ceil((t_end - t_start) / dt - 1e-9));
  all.reserve(std::size_t(std::max<std::int64_t>(n, 0)));
  for (std::int64_t w = 0; w < n; ++w) {
    const double t0 = t_start + double(w) * dt;
    const double t1 = w + 1 == n ? t_end : t_start + double(w + 1) * dt;
    all.push_back(run_window(w, t0, t1, dt / substeps_first, dt / substeps_second));
  }
  return all;
}

void CouplingScheme::start(Participant& p, const fsi::AdvanceCommand& request, const InterfaceData& in) {
  p.start_advance(request, in);
}

void CouplingScheme::finish(Participant& p, InterfaceData& out, ParticipantWindowStats& stats,
                            const fsi::AdvanceCommand& request, Sender sender) {
  const fsi::DoneReport result = p.finish_advance(out);
  stats.compute_seconds += result.compute_seconds;
  stats.substeps = std::int64_t(result.substeps);
  stats.substeps_total += std::int64_t(result.substeps);
  stats.suggested_dt = result.suggested_dt;
  stats.metrics = result.metrics;
  check_blowup(out, p.name(), request, sender);
}

void CouplingScheme::check_blowup(const InterfaceData& data, const std::string& sender_name,
                                  const fsi::AdvanceCommand& request, Sender sender) {
  auto& refs = sender == Sender::First ? blowup_reference_first_ : blowup_reference_second_;
  if (refs.size() != data.fields().size()) refs.assign(data.fields().size(), BlowupReference{});
  const auto where = [&] {
    return "coupling blow-up in window " + std::to_string(request.window) + " (t = " +
           fmt(request.t0) + " s to " + fmt(request.t1) + " s), iteration " +
           std::to_string(request.iteration) + ", scheme " + name() + ": field '";
  };
  const auto advice = [&]() -> std::string {
    return implicit()
               ? " The implicit iteration diverges: use aitken or iqn-ils acceleration, a smaller "
                 "relaxation or a smaller window."
               : " The explicit coupling is unstable (added-mass effect or a window too large "
                 "for it): use an implicit scheme (serial-implicit with aitken or iqn-ils) or a "
                 "smaller window.";
  };
  for (std::size_t f = 0; f < data.fields().size(); ++f) {
    const auto& field = data.fields()[f];
    const auto values = data.field(f);
    double m = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double v = values[i];
      if (!std::isfinite(v)) {
        const std::size_t point = i / std::size_t(std::max(1, field.components));
        const std::string id = point < data.size() ? std::to_string(data.ids()[point]) : "?";
        throw BlowUpError(where() + field.name + "' sent by '" + sender_name +
                          "' is not finite (" + fmt(v) + ") at point id " + id + "." + advice());
      }
      m = std::max(m, std::abs(v));
    }
    if (m > settings_.blowup_limit)
      throw BlowUpError(where() + field.name + "' sent by '" + sender_name + "' reached |value| = " +
                        fmt(m) + " > blowup_limit = " + fmt(settings_.blowup_limit) + "." + advice());
    auto& ref = refs[f];
    if (ref.open) {
      ref.magnitude = std::max(ref.magnitude, m);
    } else if (settings_.blowup_growth > 0.0 && m > settings_.blowup_growth * ref.magnitude) {
      throw BlowUpError(where() + field.name + "' sent by '" + sender_name + "' reached |value| = " +
                        fmt(m) + ", more than blowup_growth = " + fmt(settings_.blowup_growth) +
                        " times its reference magnitude " + fmt(ref.magnitude) +
                        " (largest |value| of the initial exchange and first window)." + advice());
    }
  }
}

std::string CouplingScheme::save() const {
  std::string out;
  bytes::put_string(out, kMagic);
  bytes::put_string(out, name());
  bytes::put_string(out, implicit() ? settings_.acceleration.method : std::string{});
  bytes::put<std::uint8_t>(out, initialized_ ? 1 : 0);
  append_bytes(last_first_, out);
  append_bytes(last_second_, out);
  bytes::put_vector(out, blowup_reference_first_);
  bytes::put_vector(out, blowup_reference_second_);
  bytes::put_string(out, save_extra());
  return out;
}

void CouplingScheme::load(const std::string& in) {
  std::size_t off = 0;
  if (bytes::get_string(in, off) != kMagic)
    throw UserError("not a coupling-scheme state (checkpoint damaged or from another version)");
  const std::string saved_name = bytes::get_string(in, off);
  const std::string saved_accel = bytes::get_string(in, off);
  const std::string accel = implicit() ? settings_.acceleration.method : std::string{};
  if (saved_name != name() || saved_accel != accel)
    throw UserError("the checkpoint holds the state of scheme '" + saved_name + "'" +
                    (saved_accel.empty() ? "" : " with " + saved_accel) +
                    ", but the scene asks for '" + name() + "'" +
                    (accel.empty() ? "" : " with " + accel) +
                    " at this time: restart with the scene that wrote the checkpoint");
  initialized_ = bytes::get<std::uint8_t>(in, off) != 0;
  last_first_ = read_bytes(in, off);
  last_second_ = read_bytes(in, off);
  blowup_reference_first_ = bytes::get_vector<BlowupReference>(in, off);
  blowup_reference_second_ = bytes::get_vector<BlowupReference>(in, off);
  load_extra(bytes::get_string(in, off));
}

void CouplingScheme::adopt_interface(const CouplingScheme& previous) {
  initialized_ = previous.initialized_;
  last_first_ = previous.last_first_;
  last_second_ = previous.last_second_;
  blowup_reference_first_ = previous.blowup_reference_first_;
  blowup_reference_second_ = previous.blowup_reference_second_;
}

}  // namespace fsi::coupling
