// fsi-oscillator: one mass of the verification oscillator as a coupled participant.
// Mass 2 receives "position" (x1) and sends "force"; mass 1 receives "force" and sends
// "position" (oscillator/include/oscillator/mass.hpp).
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "fsi/bootstrap.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/join_run.hpp"
#include "fsi/participant.hpp"
#include "fsi/program_args.hpp"
#include "fsi/timer.hpp"
#include "oscillator/mass.hpp"
#include "oscillator_schema.hpp"

namespace {
namespace fs = std::filesystem;
using fsi::oscillator::OscillatorMass;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw fsi::UserError("cannot read checkpoint file '" + p.string() + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int serve(fsi::Participant& link, const fsi::config::Scene& scene, const fsi::ProgramArgs& args) {
  const auto params = fsi::oscillator::oscillator_params(scene);
  const auto own = scene.table(args.name);
  OscillatorMass mass(params, int(own.integer("mass")));
  const fsi::coupling::OscillatorExact exact(params);
  const int idx = mass.which() - 1;
  const bool root = link.rank() == 0;
  std::optional<fsi::CsvWriter> trajectory;  // checked writes: a full disk is an error naming the file
  bool write_trajectory = own.boolean("trajectory");
  if (root) trajectory.emplace(fs::path(args.out_dir) / (args.name + ".csv"),
                               std::vector<std::string>{"t", "x", "v", "x_exact"}, true);
  double error_max = 0.0, t_now = 0.0;
  std::uint64_t last_window = ~0ull;
  bool pending = false;  // the last advanced window is not yet known to be accepted
  // A window is accepted when the next one starts, at a checkpoint or at Stop.
  auto accept = [&] {
    if (!pending) return;
    pending = false;
    const double x_exact = exact.at(t_now).x[idx];
    error_max = std::max(error_max, std::abs(mass.position() - x_exact));
    if (root && write_trajectory)
      trajectory->row(std::array<double, 4>{t_now, mass.position(), mass.velocity(), x_exact});
  };
  fsi::InterfaceData in, out({{mass.which() == 1 ? OscillatorMass::position_field : OscillatorMass::force_field, 1}}, 1);
  out.ids()[0] = 0;
  for (;;) {
    const fsi::Command c = link.next_command();
    fsi::DoneReport report;
    const double t_start = fsi::wall_seconds();
    switch (c.kind) {
      case fsi::CommandKind::Advance: {
        const auto& a = c.advance;
        // schedule-phase settings: only "trajectory" (true|false) is known here
        for (const auto& [key, val] : a.settings) {
          if (key != "trajectory" || (val != "true" && val != "false")) {
            link.error(args.name + ": unknown phase setting '" + key + "=" + val +
                           "' (fsi-oscillator accepts trajectory=true|false)",
                       fsi::ErrorKind::User);
            return 1;
          }
          accept();  // rows of the previous phase use the previous setting
          write_trajectory = val == "true";
        }
        link.receive(in);
        std::optional<double> received;
        if (in.size() > 0) received = in.values()[0];
        const fsi::coupling::WindowRequest req{std::int64_t(a.window), a.t0, a.t1, a.max_dt, int(a.iteration), a.implicit};
        if (a.iteration == 0 && a.window != last_window) accept();
        const double value = mass.advance(req, received);
        if (!std::isfinite(value)) {
          link.error("mass " + std::to_string(mass.which()) + ": non-finite state at t = " + std::to_string(a.t1),
                     fsi::ErrorKind::BlowUp);
          return 3;
        }
        if (a.t1 > a.t0) {
          last_window = a.window;
          t_now = a.t1;
          pending = true;
        }
        out.values()[0] = value;
        out.time = a.t1;
        report.window = a.window;
        report.iteration = a.iteration;
        report.substeps = std::uint64_t(mass.substeps_last());
        report.compute_seconds = fsi::wall_seconds() - t_start;
        link.done(report, out);
        break;
      }
      case fsi::CommandKind::Checkpoint: {
        accept();
        std::ostringstream s;
        s.precision(17);
        s << std::hexfloat << error_max << " " << t_now << " " << last_window << "\n" << mass.save();
        if (root) fsi::write_file_atomic(fs::path(c.directory) / (args.name + ".state"), s.str());
        link.done(report);
        break;
      }
      case fsi::CommandKind::Restore: {
        const std::string bytes = read_file(fs::path(c.directory) / (args.name + ".state"));
        std::istringstream s(bytes);
        std::string e_hex, t_hex;
        s >> e_hex >> t_hex >> last_window;
        error_max = std::strtod(e_hex.c_str(), nullptr);
        t_now = std::strtod(t_hex.c_str(), nullptr);
        s.get();
        mass.load(std::string(std::istreambuf_iterator<char>(s), {}));
        link.done(report);
        break;
      }
      case fsi::CommandKind::Stop: {
        accept();
        report.metrics["error_max"] = error_max;
        report.metrics["x_final"] = mass.position();
        report.metrics["v_final"] = mass.velocity();
        report.metrics["x_exact_final"] = exact.at(t_now).x[idx];
        report.metrics["error_final"] = std::abs(mass.position() - exact.at(t_now).x[idx]);
        report.metrics["substeps_total"] = double(mass.substeps_total());
        report.metrics["t_final"] = t_now;
        link.done(report);
        return 0;
      }
    }
  }
}
}  // namespace

int main(int argc, char** argv) {
  return fsi::run_program(argc, argv, [&](const fsi::ProgramArgs& args) {
    if (args.name.empty()) throw fsi::UserError("fsi-oscillator needs --name PARTICIPANT");
    auto scene = fsi::config::Scene::load(args.scene, args.overrides);
    scene.validate(fsi::config::common_schema(), {"*"});
    scene.validate(fsi::oscillator::oscillator_schema(args.name), {"*"});
    fsi::oscillator::oscillator_params(scene);
    if (args.check) {
      if (!args.resolved_file.empty()) fsi::write_file_atomic(args.resolved_file, scene.to_toml());
      return 0;
    }
    fsi::MpiSession mpi(argc, argv);
    try {
      auto link = fsi::join_coupled_run(args, scene, args.name, "oscillator", {"implicit", "checkpoint"});
      return serve(link, scene, args);
    } catch (const fsi::PeerFailure& e) {
      fsi::exit_without_finalize(std::string("fsi-oscillator ") + args.name + ": peer failure: " + e.what(), 4);
    }
  });
}
