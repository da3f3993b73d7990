// Runtime benchmark (issue 2): round trip of one coupling window (Advance + incoming arrays,
// Done + outgoing arrays) between the coupler and an echo participant, for 1, 1e3 and 1e5
// interface points, and the CPU share of processes that wait. One binary, two roles:
//   mpirun -np 1 bench_runtime coupler : -np R bench_runtime participant
// The coupler prints `runtime_window_us_<n>[_2ranks]: <median> us`, and
// `runtime_idle_cpu_percent[_2ranks]: <v> %` (the participant's ranks while they wait for a
// command, worst rank), `runtime_wake_us[_2ranks]: <median> us` (the round trip of a window
// after the participant waited 0.3 s) and `runtime_coupler_wait_cpu_percent: <v> %` (the coupler
// while it waits for a participant that computes).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/participant.hpp"
#include "fsi/peer_link.hpp"

namespace {
using Clock = std::chrono::steady_clock;
constexpr double kIdleSeconds = 3.0;
constexpr double kWakeIdleSeconds = 0.3;  // s: > 10 × the longest sleep between tests
constexpr std::size_t kWakeSamples = 11;

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);  // all threads of this process (I/O thread, MPI progress)
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int run_coupler() {
  fsi::TransportOptions options;
  options.name = "coupler";
  options.apply_environment();
  if (options.endpoint.empty()) options.endpoint = "tcp://127.0.0.1:*";
  auto transport = fsi::CouplerTransport::bootstrap(options);
  transport.register_participants({"echo"}, {});
  fsi::PeerLink& peer = transport.peer("echo");
  const int ranks = peer.info().ranks;
  std::string suffix;  // (GCC 12 warns falsely on "_" + std::to_string(...) here)
  if (ranks != 1) suffix.append("_").append(std::to_string(ranks)).append("ranks");

  fsi::InterfaceData incoming({{"x", 3}, {"v", 3}}), outgoing;
  fsi::AdvanceCommand a;
  a.send_fields = {{"traction", 3}};
  std::uint64_t window = 0;
  auto advance = [&](double compute_s) {
    a.window = window++;
    a.t0 = 0.0;
    a.t1 = 1.0;
    a.max_dt = compute_s;  // the echo sleeps max_dt seconds (idle measurement), 0 otherwise
    peer.start_advance(a, incoming);
    return peer.finish_advance(outgoing);
  };
  const struct {
    std::size_t points;
    const char* name;
    int windows;
  } cases[] = {{1, "1", 2000}, {1000, "1e3", 1000}, {100000, "1e5", 60}};
  for (const auto& c : cases) {
    incoming.resize(c.points);
    for (std::size_t i = 0; i < c.points; ++i) incoming.ids()[i] = static_cast<std::int64_t>(i);
    std::fill(incoming.values().begin(), incoming.values().end(), 1.0);
    for (int w = 0; w < 10; ++w) advance(0.0);
    std::vector<double> us(static_cast<std::size_t>(c.windows));
    for (auto& t : us) {
      const auto t0 = Clock::now();
      advance(0.0);
      t = 1e6 * since(t0);
    }
    if (outgoing.size() != c.points) throw fsi::UserError("echo returned a wrong point count");
    std::nth_element(us.begin(), us.begin() + static_cast<std::ptrdiff_t>(us.size() / 2), us.end());
    std::printf("runtime_window_us_%s%s: %.1f us\n", c.name, suffix.c_str(), us[us.size() / 2]);
    std::fflush(stdout);
  }
  // Participant idle: the coupler sends nothing for kIdleSeconds; the next Advance carries
  // the measured CPU share back in Done.metrics.
  incoming.resize(1);
  advance(0.0);
  std::this_thread::sleep_for(std::chrono::duration<double>(kIdleSeconds));
  const fsi::DoneReport idle = advance(0.0);
  std::printf("runtime_idle_cpu_percent%s: %.2f %%\n", suffix.c_str(),
              idle.metrics.at("idle_cpu_percent"));
  // Wake-up: the round trip of a one-point window after the participant waited kWakeIdleSeconds
  // (long enough for its ranks to sleep their longest between tests), median of kWakeSamples.
  // With the ranks asleep this is what a window whose partner computed first pays on top.
  incoming.resize(1);
  std::vector<double> wake_us(kWakeSamples);
  for (auto& t : wake_us) {
    std::this_thread::sleep_for(std::chrono::duration<double>(kWakeIdleSeconds));
    const auto t0 = Clock::now();
    advance(0.0);
    t = 1e6 * since(t0);
  }
  std::nth_element(wake_us.begin(), wake_us.begin() + kWakeSamples / 2, wake_us.end());
  std::printf("runtime_wake_us%s: %.1f us\n", suffix.c_str(), wake_us[kWakeSamples / 2]);
  // Coupler waiting for a participant that computes for kIdleSeconds.
  const double cpu0 = cpu_seconds();
  const auto t0 = Clock::now();
  advance(kIdleSeconds);
  std::printf("runtime_coupler_wait_cpu_percent%s: %.2f %%\n", suffix.c_str(),
              100.0 * (cpu_seconds() - cpu0) / since(t0));
  transport.stop_all("benchmark finished");
  return 0;
}

int run_participant() {
  fsi::TransportOptions options;
  options.name = "echo";
  options.role = "bench";
  options.apply_environment();
  auto p = fsi::Participant::bootstrap(options);
  fsi::InterfaceData in, out({{"traction", 3}});
  double cpu0 = cpu_seconds();
  auto wall0 = Clock::now();
  for (;;) {
    const fsi::Command c = p.next_command();
    // CPU share of this rank since it finished the previous command (it waited in between).
    const double local = 100.0 * (cpu_seconds() - cpu0) / std::max(1e-9, since(wall0));
    if (c.kind == fsi::CommandKind::Stop) {
      p.done({});
      break;
    }
    double worst = 0.0;
    MPI_Reduce(&local, &worst, 1, MPI_DOUBLE, MPI_MAX, 0, p.comm());
    p.receive(in);
    if (c.advance.max_dt > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(c.advance.max_dt));
    // Rank r returns the points i with i % size == r (the coupler gets all of them back).
    std::size_t mine = 0;
    for (std::size_t i = static_cast<std::size_t>(p.rank()); i < in.size();
         i += static_cast<std::size_t>(p.size()))
      ++mine;
    out.resize(mine);
    auto traction = out.field(0);
    const auto x = in.field(0);
    std::size_t k = 0;
    for (std::size_t i = static_cast<std::size_t>(p.rank()); i < in.size();
         i += static_cast<std::size_t>(p.size()), ++k) {
      out.ids()[k] = in.ids()[i];
      for (int d = 0; d < 3; ++d) traction[3 * k + d] = -x[3 * i + d];
    }
    fsi::DoneReport report;
    report.metrics["idle_cpu_percent"] = worst;
    p.done(report, out);
    cpu0 = cpu_seconds();
    wall0 = Clock::now();
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  fsi::MpiSession mpi(argc, argv);
  const std::string role = argc > 1 ? argv[1] : "";
  try {
    if (role == "coupler") return run_coupler();
    if (role == "participant") return run_participant();
    std::fprintf(stderr, "usage: bench_runtime coupler|participant (see bench/runtime/run.sh)\n");
    return 2;
  } catch (const std::exception& e) {
    fsi::exit_without_finalize(std::string("bench_runtime: ") + e.what(), 3);
  }
}
