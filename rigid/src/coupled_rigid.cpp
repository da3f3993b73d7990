#include "fsi/rigid/coupled_rigid.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/output.hpp"

namespace fsi::rigid {

namespace {
namespace fs = std::filesystem;

class CoupledRigid final : public CoupledSolver {
 public:
  CoupledRigid(RigidBody body, int rank, std::string name, fs::path out)
      : body_(std::move(body)), rank_(rank), name_(std::move(name)), out_(std::move(out)) {
    // Rank 0 holds the body; other ranks (if any) own no markers.
    if (rank_ == 0) owned_.assign(body_.ids().begin(), body_.ids().end());
  }

  InterfaceData& incoming() override { return loads_; }
  bool by_id() const override { return true; }
  std::span<const std::int64_t> owned_ids() override { return owned_; }
  double time() const override { return body_.time(); }

  void save() override { saved_ = {body_.serialize(), impulse_}; }
  void restore() override {
    body_.deserialize(saved_.body, "the saved window state");
    impulse_ = saved_.impulse;
  }

  // fsi-solid's phase settings mean nothing for a rigid body; they are accepted so that one
  // scene runs with either program.
  void apply_setting(const std::string& key, const std::string& value) override {
    if (key == "breaking" && (value == "true" || value == "false")) return;
    throw UserError("fsi-rigid accepts the phase setting \"breaking\" (true|false, no effect on a rigid "
                    "body), not \"" + key + "\" = \"" + value + "\"");
  }

  void advance(const Window& w) override {
    const AdvanceCommand& a = w.command;
    if (rank_ == 0) {
      if (w.received > 0) {
        const int ti = loads_.field_index("traction");
        if (ti < 0 || loads_.fields()[std::size_t(ti)].components != 3)
          throw UserError("fsi-rigid expects \"traction:3\" from its partner");
        body_.apply_tractions(loads_.field(std::size_t(ti)));  // at the markers the fluid used (t0)
      }
      for (int c = 0; c < 3; ++c) impulse_[std::size_t(c)] += body_.load().force[std::size_t(c)] * (a.t1 - a.t0);
      if (a.t1 > a.t0) record(a);
    }
    body_.set_time(a.t1);
    fill_markers(a);
  }
  const InterfaceData& outgoing(const AdvanceCommand&) override { return out_part_; }
  void window_metrics(MetricMap& m) override {
    const auto& l = body_.load();
    m["force_x"] = l.force[0];
    m["force_y"] = l.force[1];
    m["force_z"] = l.force[2];
  }

  void write_checkpoint(const fs::path& dir) override {
    if (rank_ != 0) return;
    char imp[160];
    std::snprintf(imp, sizeof imp, "%.17g %.17g %.17g %llu\n", impulse_[0], impulse_[1], impulse_[2],
                  static_cast<unsigned long long>(windows_));
    write_file_atomic(dir / (name_ + "_rigid.txt"), body_.serialize() + imp);
  }
  void read_checkpoint(const fs::path& dir) override {
    const fs::path file = dir / (name_ + "_rigid.txt");
    std::ifstream in(file);
    if (!in) throw UserError("fsi-rigid cannot restore: '" + file.string() + "' is missing or unreadable");
    std::stringstream text;
    text << in.rdbuf();
    const std::string all = text.str();
    body_.deserialize(all, file.string());
    std::istringstream rest(all);
    std::string line;
    for (int i = 0; i < 4 && std::getline(rest, line); ++i) {
    }
    unsigned long long windows = 0;
    if (!(rest >> impulse_[0] >> impulse_[1] >> impulse_[2] >> windows))
      throw UserError("fsi-rigid cannot restore: '" + file.string() + "' has no impulse line");
    windows_ = windows;
  }

  void finish(MetricMap& m) override {
    if (rank_ != 0) return;
    const auto& l = body_.load();
    for (int c = 0; c < 3; ++c) {
      const std::string axis(1, char('x' + c));
      m["force_" + axis] = l.force[std::size_t(c)];
      m["torque_" + axis] = l.torque[std::size_t(c)];
      m["impulse_" + axis] = impulse_[std::size_t(c)];
    }
    m["markers"] = double(body_.marker_count());
    m["t_final"] = body_.time();
    flush_row();
    fs::create_directories(out_);
    write_file_atomic(out_ / "history.csv", history_.str());
  }

 private:
  // One history row per window; an implicit window's later iterations replace its row.
  void record(const AdvanceCommand& a) {
    if (a.window != last_window_) {
      flush_row();
      last_window_ = a.window;
      ++windows_;
    }
    const auto& l = body_.load();
    std::snprintf(pending_row_.data(), pending_row_.size(), "%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                  static_cast<unsigned long long>(a.window), a.t0, a.t1, l.force[0], l.force[1], l.force[2],
                  l.torque[0], l.torque[1], l.torque[2]);
  }
  void flush_row() {
    if (history_.tellp() == 0) history_ << "window,t0,t1,force_x,force_y,force_z,torque_x,torque_y,torque_z\n";
    if (pending_row_[0] != '\0') history_ << pending_row_.data();
    pending_row_[0] = '\0';
  }

  void fill_markers(const AdvanceCommand& a) {
    if (out_part_.fields() != a.send_fields) out_part_.set_fields(a.send_fields);
    const std::size_t n = rank_ == 0 ? body_.marker_count() : 0;
    out_part_.resize(n);
    out_part_.time = a.t1;
    if (n == 0) return;
    std::copy(body_.ids().begin(), body_.ids().end(), out_part_.ids().begin());
    for (std::size_t f = 0; f < out_part_.fields().size(); ++f) {
      const FieldSpec& spec = out_part_.fields()[f];
      const auto v = out_part_.field(f);
      if (spec.name == "position" && spec.components == 3) body_.positions(v);
      else if (spec.name == "velocity" && spec.components == 3) body_.velocities(v);
      else if (spec.name == "normal" && spec.components == 3) body_.normals(v);
      else if (spec.name == "area" && spec.components == 1) body_.areas(v);
      else
        throw UserError("fsi-rigid sends position:3, velocity:3, normal:3 and area:1, not \"" + spec.name + ":" +
                        std::to_string(spec.components) + "\"");
    }
  }

  struct Saved {
    std::string body;
    std::array<double, 3> impulse{};
  };
  RigidBody body_;
  int rank_;
  std::string name_;
  fs::path out_;
  std::vector<std::int64_t> owned_;
  InterfaceData loads_, out_part_;
  std::array<double, 3> impulse_{};  // N s, Σ over windows of F (t1 − t0)
  std::uint64_t windows_ = 0, last_window_ = ~0ull;
  std::ostringstream history_;
  std::array<char, 400> pending_row_{};  // the current window's row, written when the next begins
  Saved saved_;
};

}  // namespace

std::unique_ptr<CoupledSolver> make_coupled_rigid(RigidBody body, int rank, std::string name, fs::path out_dir) {
  return std::make_unique<CoupledRigid>(std::move(body), rank, std::move(name), std::move(out_dir));
}

}  // namespace fsi::rigid
