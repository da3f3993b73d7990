// The participant rules of fsi::serve (fsi/coupled_solver.hpp) as LocalParticipant applies them
// to a CoupledSolver: by-id incoming data with zeros for ids the partner did not send, the
// window-start check, save/restore, the substep rule fixed at iteration 0.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coupler/local_participant.hpp"
#include "fsi/error.hpp"

namespace {

// Steps a clock; echoes its incoming field "t" as "echo"; records what serve asked of it.
class ToySolver final : public fsi::CoupledSolver {
 public:
  explicit ToySolver(bool by_id) : by_id_(by_id), out_({{"echo", 1}}, 0) {}
  fsi::InterfaceData& incoming() override { return in_; }
  bool by_id() const override { return by_id_; }
  std::span<const std::int64_t> owned_ids() override { return owned; }
  double time() const override { return t_; }
  double stable_dt() const override { return stable; }
  void save() override {
    ++saves;
    saved_t_ = t_;
  }
  void restore() override {
    ++restores;
    t_ = saved_t_;
  }
  void apply_setting(const std::string& key, const std::string& value) override {
    if (key != "colour") throw fsi::UserError("no setting " + key);
    colour = value;
  }
  void advance(const fsi::Window& w) override {
    substeps.push_back(w.substeps);
    dts.push_back(w.dt);
    received = w.received;
    t_ = w.command.t1;
    out_ = in_;
  }
  const fsi::InterfaceData& outgoing(const fsi::AdvanceCommand&) override { return out_; }
  void write_checkpoint(const std::filesystem::path&) override {}
  void read_checkpoint(const std::filesystem::path&) override {}
  void finish(fsi::MetricMap&) override {}

  std::vector<std::int64_t> owned;
  double stable = 0.0;
  int saves = 0, restores = 0;
  std::vector<std::int64_t> substeps;
  std::vector<double> dts;
  std::size_t received = 0;
  std::string colour;

 private:
  bool by_id_;
  double t_ = 0.0, saved_t_ = 0.0;
  fsi::InterfaceData in_, out_;
};

fsi::AdvanceCommand command(std::uint64_t window, double t0, double t1, std::uint32_t iteration = 0,
                            bool implicit = false, double max_dt = 0.0) {
  fsi::AdvanceCommand a;
  a.window = window;
  a.t0 = t0;
  a.t1 = t1;
  a.iteration = iteration;
  a.implicit = implicit;
  a.max_dt = max_dt;
  return a;
}

fsi::InterfaceData tractions(std::vector<std::int64_t> ids, std::vector<double> values) {
  fsi::InterfaceData d({{"t", 1}}, ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    d.ids()[i] = ids[i];
    d.field("t")[i] = values[i];
  }
  return d;
}

}  // namespace

TEST(LocalParticipant, ByIdSolverGetsZerosForIdsThePartnerDidNotSend) {
  ToySolver s(true);
  s.owned = {5, 6, 7};
  fsi::coupling::LocalParticipant p(s, "toy");
  const auto a = command(0, 0.0, 0.1);
  p.start_advance(a, tractions({7, 5, 9}, {70.0, 50.0, 90.0}));
  fsi::InterfaceData out;
  p.finish_advance(out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out.ids()[0], 5);
  EXPECT_EQ(out.ids()[2], 7);
  EXPECT_EQ(out.field("t")[0], 50.0);
  EXPECT_EQ(out.field("t")[1], 0.0);
  EXPECT_EQ(out.field("t")[2], 70.0);
  EXPECT_EQ(s.received, 2u);
  // The owned set changes (a crack): looked up again.
  s.owned = {6, 9};
  const auto b = command(1, 0.1, 0.2);
  p.start_advance(b, tractions({7, 5, 9}, {71.0, 51.0, 91.0}));
  p.finish_advance(out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.field("t")[0], 0.0);
  EXPECT_EQ(out.field("t")[1], 91.0);
  EXPECT_EQ(s.received, 1u);
}

TEST(LocalParticipant, WindowMustStartAtTheSolversTime) {
  ToySolver s(false);
  fsi::coupling::LocalParticipant p(s, "toy");
  const auto a = command(0, 0.5, 0.6);
  try {
    p.start_advance(a, tractions({1}, {1.0}));
    FAIL() << "no error";
  } catch (const fsi::UserError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("toy is at t = 0 s but window 0 starts at t0 = 0.5 s"), std::string::npos) << msg;
  }
}

TEST(LocalParticipant, ImplicitIterationsSaveRestoreAndKeepTheirSubsteps) {
  ToySolver s(false);
  s.stable = 0.03;
  fsi::coupling::LocalParticipant p(s, "toy");
  fsi::InterfaceData out;
  const auto it0 = command(0, 0.0, 0.1, 0, true);
  p.start_advance(it0, tractions({1}, {1.0}));
  p.finish_advance(out);
  s.stable = 0.01;  // the solver's limit changes during the window: the count does not
  const auto it1 = command(0, 0.0, 0.1, 1, true);
  p.start_advance(it1, tractions({1}, {2.0}));
  p.finish_advance(out);
  EXPECT_EQ(s.saves, 1);
  EXPECT_EQ(s.restores, 1);
  ASSERT_EQ(s.substeps.size(), 2u);
  EXPECT_EQ(s.substeps[0], 4);  // ceil(0.1 / 0.03)
  EXPECT_EQ(s.substeps[1], 4);
  EXPECT_DOUBLE_EQ(s.dts[1], 0.025);
  // The next window takes the new limit, and max_dt when it is smaller.
  const auto w1 = command(1, 0.1, 0.2, 0, true, 0.05);
  p.start_advance(w1, tractions({1}, {3.0}));
  p.finish_advance(out);
  EXPECT_EQ(s.substeps[2], 10);
  // A restore without the save of the same window breaks the protocol.
  const auto stray = command(5, 0.2, 0.3, 2, true);
  EXPECT_THROW(p.start_advance(stray, tractions({1}, {1.0})), fsi::UserError);
  const auto explicit_iteration = command(1, 0.2, 0.3, 1, false);
  EXPECT_THROW(p.start_advance(explicit_iteration, tractions({1}, {1.0})), fsi::UserError);
}

TEST(LocalParticipant, PhaseSettingsReachTheSolver) {
  ToySolver s(false);
  fsi::coupling::LocalParticipant p(s, "toy");
  auto a = command(0, 0.0, 0.1);
  a.settings = {{"colour", "blue"}};
  p.start_advance(a, tractions({1}, {1.0}));
  EXPECT_EQ(s.colour, "blue");
  auto b = command(1, 0.1, 0.2);
  b.settings = {{"flavour", "x"}};
  EXPECT_THROW(p.start_advance(b, tractions({1}, {1.0})), fsi::UserError);
}

TEST(SubstepRule, SmallerOfStableStepAndMaxDtWithRoundOffSlack) {
  EXPECT_EQ(fsi::plan_substeps(1.0, 0.3, 0.25).substeps, 4);
  EXPECT_EQ(fsi::plan_substeps(1.0, 0.25, 0.0).substeps, 4);
  EXPECT_EQ(fsi::plan_substeps(1.0, 0.0, 0.0).substeps, 1);
  EXPECT_EQ(fsi::plan_substeps(1.0, 0.0, 0.1).substeps, 10);  // 1 / 0.1 is 10 up to round-off
  EXPECT_EQ(fsi::plan_substeps(0.3, 0.1, 0.0).substeps, 3);
  EXPECT_EQ(fsi::plan_substeps(1.0, 2.0, 0.0).substeps, 1);
  EXPECT_EQ(fsi::plan_substeps(0.0, 0.1, 0.0).substeps, 0);  // the initial exchange
  EXPECT_DOUBLE_EQ(fsi::plan_substeps(1.0, 0.3, 0.0).dt, 0.25);
}
