#pragma once
// One oscillator mass as a fsi::CoupledSolver (fsi/coupled_solver.hpp): fsi-oscillator serves it
// to the coupler (oscillator/app/main.cpp), the unit tests run it in-process
// (OscillatorParticipant). Interface: one point (id = the mass, 1 or 2) with one field, the
// partner's value in, the own value out (mass.hpp). A window is accepted when the next one
// starts, at a checkpoint or at Stop: then the error against the exact solution is taken and,
// with a trajectory file, a row t, x, v, x_exact written.
// Phase setting: trajectory = true|false (rows from the phase's first window on).
// Checkpoint: DIR/<name>.state (hex floats and the mass's bytes). Stop metrics: error_max,
// x_final, v_final, x_exact_final, error_final, substeps_total, t_final.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "fsi/coupled_solver.hpp"
#include "fsi/output.hpp"
#include "oscillator/exact.hpp"
#include "oscillator/mass.hpp"

namespace fsi::oscillator {

struct OscillatorOutput {
  std::filesystem::path trajectory;  // CSV appended to (empty: none, e.g. ranks > 0, tests)
  bool write_trajectory = true;      // initial setting (phases may switch it)
  bool write_files = true;           // this rank writes the checkpoint file
};

class OscillatorSolver final : public fsi::CoupledSolver {
 public:
  OscillatorSolver(const OscillatorParams& params, int which, std::string name, OscillatorOutput output = {});

  fsi::InterfaceData& incoming() override { return in_; }
  double time() const override { return mass_.time(); }
  void save() override { mass_.save_state(); }
  void restore() override { mass_.restore_state(); }
  void apply_setting(const std::string& key, const std::string& value) override;
  void advance(const fsi::Window& window) override;
  const fsi::InterfaceData& outgoing(const fsi::AdvanceCommand&) override { return out_; }
  void write_checkpoint(const std::filesystem::path& dir) override;
  void read_checkpoint(const std::filesystem::path& dir) override;
  void finish(fsi::MetricMap& metrics) override;

  OscillatorMass& mass() { return mass_; }
  const OscillatorMass& mass() const { return mass_; }
  const std::string& name() const { return name_; }

 private:
  void accept();

  OscillatorMass mass_;
  OscillatorExact exact_;
  std::string name_;
  OscillatorOutput output_;
  std::optional<fsi::CsvWriter> trajectory_;  // checked writes: a full disk is an error naming the file
  bool write_trajectory_;   // the setting in force for accepted rows
  bool next_trajectory_;    // the setting from the window being advanced on
  fsi::InterfaceData in_, out_;
  double error_max_ = 0.0;  // m, over accepted windows
  std::uint64_t last_window_ = ~0ull;
  bool pending_ = false;  // the last advanced window is not yet known to be accepted
};

}  // namespace fsi::oscillator
