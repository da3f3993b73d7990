// Implicit schemes: the window is repeated until converged.
// serial-implicit: fixed point on second's data x_s -> first(x_s) -> second(.) = H(x_s).
// parallel-implicit: fixed point on both, (x_s, x_f) -> (second(x_f), first(x_s)).
// The accelerated vector is scaled per field by the RMS of the field's output at the window's
// first iteration (so that, e.g., positions and forces weigh alike in Aitken's and IQN-ILS's
// products; see update_scales); residuals for the convergence criteria are unscaled, per field.
#include <cmath>
#include <algorithm>
#include <span>
#include <sstream>
#include <utility>

#include "scheme_bytes.hpp"
#include "scheme_kinds.hpp"

namespace fsi::coupling {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

struct FieldVerdict {
  ResidualNorms worst{};
  std::size_t worst_field = 0;  // index into the data's fields (name looked up on failure)
  bool satisfied = true;
};

template <class Accelerated>
FieldVerdict judge(const InterfaceData& in, const InterfaceData& out, const ConvergenceCriteria& c,
                   Accelerated&& accelerated) {
  FieldVerdict v;
  bool first = true;
  for (std::size_t f = 0; f < out.fields().size(); ++f) {
    if (!accelerated(out.fields()[f].name)) continue;  // passed through, not iterated on
    const ResidualNorms r = residual_norms(in.field(f), out.field(f));
    v.satisfied = v.satisfied && c.satisfied(r);
    if (first || r.relative > v.worst.relative ||
        (r.relative == v.worst.relative && r.absolute > v.worst.absolute)) {
      v.worst = r;
      v.worst_field = f;
      first = false;
    }
  }
  return v;
}

class ImplicitScheme final : public CouplingScheme {
 public:
  ImplicitScheme(bool serial, const SchemeSettings& s, Participant& first, Participant& second)
      : CouplingScheme(s, first, second),
        serial_(serial),
        acceleration_(make_acceleration(s.acceleration)),
        accelerated_{&settings_.accelerated_fields} {
    const auto& c = s.convergence;
    if (!(c.absolute_limit > 0.0) && !(c.relative_limit > 0.0))
      throw UserError("coupling.convergence: set an absolute or a relative residual limit > 0");
    if (c.absolute_limit < 0.0 || c.relative_limit < 0.0)
      throw UserError("coupling.convergence: residual limits must be >= 0");
    if (s.extrapolation != 0 && s.extrapolation != 1)
      throw UserError("coupling.extrapolation must be 0 (last values) or 1 (linear), got " +
                      std::to_string(s.extrapolation));
    if (c.min_iterations < 1 || c.max_iterations < c.min_iterations)
      throw UserError("coupling.convergence: need 1 <= min_iterations <= max_iterations (got " +
                      std::to_string(c.min_iterations) + " and " +
                      std::to_string(c.max_iterations) + ")");
  }
  std::string name() const override { return serial_ ? "serial-implicit" : "parallel-implicit"; }
  bool implicit() const override { return true; }

 protected:
  void advance(const fsi::AdvanceCommand& r1, const fsi::AdvanceCommand& r2, WindowStats& stats) override {
    const ConvergenceCriteria& crit = settings_.convergence;
    in_second_ = last_second_;  // initial guess: the last accepted values ...
    in_first_ = last_first_;
    const double span = r1.t1 - r1.t0;
    if (settings_.extrapolation == 1 && has_previous_) {  // ... or linear extrapolation
      const double ratio = span / previous_span_;
      extrapolate(previous_second_, last_second_, ratio, in_second_);
      if (!serial_) extrapolate(previous_first_, last_first_, ratio, in_first_);
    }
    for (int k = 0;; ++k) {
      if (k == 0) check_accelerated_fields();
      q1_ = r1;  // members: no allocation (the commands carry no fields or settings)
      q2_ = r2;
      q1_.iteration = std::uint32_t(k);
      q2_.iteration = std::uint32_t(k);
      const fsi::AdvanceCommand& q1 = q1_;
      const fsi::AdvanceCommand& q2 = q2_;
      if (serial_) {
        start(first_, q1, in_second_);
        finish(first_, out_first_, stats.first, q1, Sender::First);
        start(second_, q2, out_first_);
        finish(second_, out_second_, stats.second, q2, Sender::Second);
      } else {
        start(first_, q1, in_second_);
        start(second_, q2, in_first_);
        finish(first_, out_first_, stats.first, q1, Sender::First);
        finish(second_, out_second_, stats.second, q2, Sender::Second);
      }
      stats.iterations = k + 1;
      const bool layout_ok =
          same_layout(in_second_, out_second_) && (serial_ || same_layout(in_first_, out_first_));
      bool converged = layout_ok && k + 1 >= crit.min_iterations;
      FieldVerdict vs, vf;
      if (layout_ok) {
        vs = judge(in_second_, out_second_, crit, accelerated_);
        stats.residual_second = vs.worst;
        converged = converged && vs.satisfied;
        if (!serial_) {
          vf = judge(in_first_, out_first_, crit, accelerated_);
          stats.residual_first = vf.worst;
          converged = converged && vf.satisfied;
        }
      }
      if (converged) return accept(span);
      if (k + 1 >= crit.max_iterations) {
        if (!settings_.continue_unconverged) fail(q1, vs, vf, layout_ok);
        stats.converged = false;
        return accept(span);
      }
      if (!layout_ok) {  // a point set changed: start the iteration afresh from the new data
        acceleration_ = make_acceleration(settings_.acceleration);
        scales_.clear();
        largest_rms_.clear();
        in_second_ = out_second_;
        if (!serial_) in_first_ = out_first_;
        continue;
      }
      accelerate(k);
    }
  }

  std::string save_extra() const override {
    std::string out;
    bytes::put_string(out, acceleration_->save());
    bytes::put_vector(out, scales_);
    bytes::put_vector(out, largest_rms_);
    bytes::put<std::uint8_t>(out, has_previous_ ? 1 : 0);
    bytes::put(out, previous_span_);
    append_bytes(previous_second_, out);
    append_bytes(previous_first_, out);
    return out;
  }
  void load_extra(const std::string& in) override {
    std::size_t off = 0;
    acceleration_->load(bytes::get_string(in, off));
    scales_ = bytes::get_vector<double>(in, off);
    largest_rms_ = bytes::get_vector<double>(in, off);
    has_previous_ = bytes::get<std::uint8_t>(in, off) != 0;
    previous_span_ = bytes::get<double>(in, off);
    previous_second_ = read_bytes(in, off);
    previous_first_ = read_bytes(in, off);
  }

 private:
  // Accelerated data, in order: second's fields, then (parallel) first's fields.
  template <class F>
  void for_each_segment(F&& f) {
    std::size_t seg = 0;
    std::size_t offset = 0;
    const auto walk = [&](InterfaceData& in, InterfaceData& out) {
      for (std::size_t i = 0; i < out.fields().size(); ++i) {
        if (!accelerated_(out.fields()[i].name)) continue;
        f(seg, offset, in.field(i), out.field(i));
        offset += out.field(i).size();
        ++seg;
      }
    };
    walk(in_second_, out_second_);
    if (!serial_) walk(in_first_, out_first_);
  }

  void accelerate(int iteration) {
    std::size_t n = 0;
    std::size_t nseg = 0;
    for_each_segment([&](std::size_t, std::size_t, std::span<double>, std::span<double> out) {
      n += out.size();
      ++nseg;
    });
    if (x_.size() != n) {  // allocation only when the point set changes
      x_.assign(n, 0.0);
      h_.assign(n, 0.0);
      next_.assign(n, 0.0);
    }
    if (scales_.size() != nseg) {  // new point set: fresh scales
      scales_.assign(nseg, 0.0);
      largest_rms_.assign(nseg, 0.0);
    }
    if (nseg > 0 && (iteration == 0 || scales_[0] == 0.0)) update_scales(n);
    for_each_segment([&](std::size_t seg, std::size_t off, std::span<double> in,
                         std::span<double> out) {
      const double inv = 1.0 / scales_[seg];
      for (std::size_t i = 0; i < in.size(); ++i) {
        x_[off + i] = in[i] * inv;
        h_[off + i] = out[i] * inv;
      }
    });
    acceleration_->compute(iteration, x_, h_, next_);
    // New inputs: the outputs (fields not accelerated pass through), accelerated values from
    // next_.
    for_each_segment([&](std::size_t seg, std::size_t off, std::span<double> in,
                         std::span<double> out) {
      (void)out;
      for (std::size_t i = 0; i < in.size(); ++i) in[i] = next_[off + i] * scales_[seg];
    });
    copy_passed_through(out_second_, in_second_);
    if (!serial_) copy_passed_through(out_first_, in_first_);
  }

  // Fields that are not accelerated take their latest output as the next input.
  void copy_passed_through(const InterfaceData& out, InterfaceData& in) {
    in.time = out.time;
    std::copy(out.ids().begin(), out.ids().end(), in.ids().begin());  // same size (layout checked)
    for (std::size_t i = 0; i < out.fields().size(); ++i)
      if (!accelerated_(out.fields()[i].name))
        std::copy(out.field(i).begin(), out.field(i).end(), in.field(i).begin());
  }

  // Every name in accelerated_fields must be sent by a participant (a typo would silently
  // leave the data unaccelerated and unchecked).
  void check_accelerated_fields() const {
    for (const auto& name : settings_.accelerated_fields) {
      const bool found = last_second_.field_index(name) >= 0 ||
                         (!serial_ && last_first_.field_index(name) >= 0);
      if (found) continue;
      std::string have;
      const auto list = [&](const InterfaceData& d) {
        for (const auto& f : d.fields()) have += (have.empty() ? "" : ", ") + f.name;
      };
      list(last_second_);
      if (!serial_) list(last_first_);
      throw UserError("coupling.accelerated_fields names '" + name + "', which " +
                      (serial_ ? "the second participant ('" + second_.name() + "') does"
                               : "neither participant does") +
                      " not send; fields iterated on by " + this->name() + ": " +
                      (have.empty() ? "none" : have));
    }
  }

  // Per-field scale: the largest RMS of the field's output at a window's first iteration so
  // far (an oscillating field keeps its amplitude as scale instead of dominating the least
  // squares near a zero crossing; a field that starts at zero, e.g. a velocity at rest, gets a
  // scale once it moves), 1 while the field has always been zero. When a scale grows, the
  // acceleration's stored history is rescaled so that old and new columns agree.
  void update_scales(std::size_t n) {
    bool changed = false;
    if (factor_.size() != n) factor_.assign(n, 1.0);
    for_each_segment([&](std::size_t seg, std::size_t off, std::span<const double>,
                         std::span<const double> out) {
      double s2 = 0.0;
      for (double v : out) s2 += v * v;
      const double rms = out.empty() ? 0.0 : std::sqrt(s2 / double(out.size()));
      if (std::isfinite(rms)) largest_rms_[seg] = std::max(largest_rms_[seg], rms);
      const double scale = largest_rms_[seg] > 0.0 ? largest_rms_[seg] : 1.0;
      const double old = scales_[seg] > 0.0 ? scales_[seg] : scale;
      for (std::size_t i = 0; i < out.size(); ++i) factor_[off + i] = old / scale;
      changed = changed || old != scale;
      scales_[seg] = scale;
    });
    if (changed) acceleration_->rescale(factor_);
  }

  // Linear extrapolation of the accelerated fields over the next window (ratio = its size over
  // the last one's); fields whose point set changed keep the last values.
  void extrapolate(const InterfaceData& previous, const InterfaceData& last, double ratio,
                   InterfaceData& guess) const {
    if (!same_layout(previous, last)) return;
    for (std::size_t f = 0; f < last.fields().size(); ++f) {
      if (!accelerated_(last.fields()[f].name)) continue;
      const auto a = previous.field(f);
      const auto b = last.field(f);
      auto g = guess.field(f);
      for (std::size_t i = 0; i < b.size(); ++i) g[i] = b[i] + ratio * (b[i] - a[i]);
    }
  }

  void accept(double span) {
    if (settings_.extrapolation == 1) {  // copies reuse capacity: no allocation
      previous_second_ = last_second_;
      previous_first_ = last_first_;
      previous_span_ = span;
      has_previous_ = true;
    }
    acceleration_->window_done();
    std::swap(last_first_, out_first_);
    std::swap(last_second_, out_second_);
  }

  [[noreturn]] void fail(const fsi::AdvanceCommand& r, const FieldVerdict& vs, const FieldVerdict& vf,
                         bool layout_ok) const {
    const auto& c = settings_.convergence;
    std::string what;
    const auto describe = [&](const FieldVerdict& v, const InterfaceData& data,
                              const std::string& sender) {
      const std::string field =
          v.worst_field < data.fields().size() ? data.fields()[v.worst_field].name : "?";
      what += " field '" + field + "' sent by '" + sender + "': relative residual " +
              fmt(v.worst.relative) + " (limit " +
              (c.relative_limit > 0.0 ? fmt(c.relative_limit) : std::string("unused")) +
              "), absolute " + fmt(v.worst.absolute) + " (limit " +
              (c.absolute_limit > 0.0 ? fmt(c.absolute_limit) : std::string("unused")) + ");";
    };
    if (!layout_ok) {
      what = " a participant changed its point set in the last iteration;";
    } else {
      describe(vs, out_second_, second_.name());
      if (!serial_) describe(vf, out_first_, first_.name());
    }
    throw ConvergenceError(
        "coupling window " + std::to_string(r.window) + " (t = " + fmt(r.t0) + " s to " +
        fmt(r.t1) + " s) did not converge in max_iterations = " + std::to_string(c.max_iterations) +
        " iterations of " + name() + " with " + settings_.acceleration.method +
        " acceleration:" + what +
        " raise coupling.convergence.max_iterations, use iqn-ils acceleration or a smaller "
        "window, or set coupling.continue_unconverged = true to accept such windows");
  }

  // Whether a field is iterated on (accelerated and judged): all when the list is empty.
  struct AcceleratedFields {
    const std::vector<std::string>* names;
    bool operator()(const std::string& field) const {
      if (names->empty()) return true;
      for (const auto& n : *names)
        if (n == field) return true;
      return false;
    }
  };

  bool serial_;
  std::unique_ptr<Acceleration> acceleration_;
  AcceleratedFields accelerated_;
  fsi::AdvanceCommand q1_, q2_;           // the current iteration's commands
  InterfaceData in_first_, in_second_;    // inputs of the current iteration
  InterfaceData out_first_, out_second_;  // outputs of the current iteration
  std::vector<double> x_, h_, next_;      // scaled accelerated vectors
  std::vector<double> scales_;            // per accelerated field (0 = not set yet)
  std::vector<double> largest_rms_;       // per accelerated field, over the run
  std::vector<double> factor_;            // per value: old scale / new scale
  InterfaceData previous_first_, previous_second_;  // accepted values one window before last
  double previous_span_ = 0.0;                       // size of the last window
  bool has_previous_ = false;
};

}  // namespace

std::unique_ptr<CouplingScheme> make_implicit_scheme(bool serial, const SchemeSettings& settings,
                                                     Participant& first, Participant& second) {
  return std::make_unique<ImplicitScheme>(serial, settings, first, second);
}

}  // namespace fsi::coupling
