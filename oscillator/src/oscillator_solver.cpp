// One oscillator mass as a coupled solver (oscillator_solver.hpp).
#include "oscillator/oscillator_solver.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "fsi/error.hpp"
#include "fsi/output.hpp"

namespace fsi::oscillator {
namespace fs = std::filesystem;

namespace {
std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw UserError("cannot read checkpoint file '" + p.string() + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

OscillatorSolver::OscillatorSolver(const OscillatorParams& params, int which, std::string name,
                                   OscillatorOutput output)
    : mass_(params, which),
      exact_(params),
      name_(std::move(name)),
      output_(std::move(output)),
      write_trajectory_(output_.write_trajectory),
      next_trajectory_(output_.write_trajectory),
      out_({{mass_.sends(), 1}}, 1) {
  out_.ids()[0] = which;
  if (!output_.trajectory.empty()) {
    trajectory_.emplace(output_.trajectory, std::vector<std::string>{"t", "x", "v", "x_exact"}, true);
  }
}

void OscillatorSolver::apply_setting(const std::string& key, const std::string& value) {
  if (key != "trajectory" || (value != "true" && value != "false"))
    throw UserError("unknown phase setting '" + key + "=" + value +
                    "' (fsi-oscillator accepts trajectory=true|false)");
  next_trajectory_ = value == "true";
}

void OscillatorSolver::accept() {
  if (!pending_) return;
  pending_ = false;
  const double x_exact = exact_.at(mass_.time()).x[std::size_t(mass_.which() - 1)];
  error_max_ = std::max(error_max_, std::abs(mass_.position() - x_exact));
  if (trajectory_ && write_trajectory_)
    trajectory_->row(std::array<double, 4>{mass_.time(), mass_.position(), mass_.velocity(), x_exact});
}

void OscillatorSolver::advance(const fsi::Window& window) {
  const fsi::AdvanceCommand& a = window.command;
  std::optional<double> received;
  if (in_.size() > 0) {
    const int f = in_.field_index(mass_.receives());
    if (f < 0 || in_.size() != 1 || in_.fields()[std::size_t(f)].components != 1)
      throw UserError(std::string("expected one point with field '") + mass_.receives() + "'");
    received = in_.field(std::size_t(f))[0];
  }
  if (a.iteration == 0 && a.window != last_window_) accept();  // rows of the last phase: its setting
  write_trajectory_ = next_trajectory_;
  const double value = mass_.advance(window, received);
  if (!std::isfinite(value))
    throw BlowUpError("mass " + std::to_string(mass_.which()) + ": non-finite state at t = " +
                      std::to_string(a.t1));
  if (window.substeps > 0) {
    last_window_ = a.window;
    pending_ = true;
  }
  out_.values()[0] = value;
  out_.time = a.t1;
}

void OscillatorSolver::write_checkpoint(const fs::path& dir) {
  accept();
  if (!output_.write_files) return;
  std::ostringstream s;
  s << std::hexfloat << error_max_ << " " << last_window_ << "\n" << mass_.save();
  fsi::write_file_atomic(dir / (name_ + ".state"), s.str());
}

void OscillatorSolver::read_checkpoint(const fs::path& dir) {
  const std::string bytes = read_file(dir / (name_ + ".state"));
  std::istringstream s(bytes);
  std::string e_hex;
  s >> e_hex >> last_window_;
  if (!s) throw UserError("checkpoint file '" + (dir / (name_ + ".state")).string() + "' is damaged");
  error_max_ = std::strtod(e_hex.c_str(), nullptr);
  s.get();
  mass_.load(std::string(std::istreambuf_iterator<char>(s), {}));
  pending_ = false;
}

void OscillatorSolver::finish(fsi::MetricMap& metrics) {
  accept();
  const double x_exact = exact_.at(mass_.time()).x[std::size_t(mass_.which() - 1)];
  metrics["error_max"] = error_max_;
  metrics["x_final"] = mass_.position();
  metrics["v_final"] = mass_.velocity();
  metrics["x_exact_final"] = x_exact;
  metrics["error_final"] = std::abs(mass_.position() - x_exact);
  metrics["substeps_total"] = double(mass_.substeps_total());
  metrics["t_final"] = mass_.time();
}

}  // namespace fsi::oscillator
