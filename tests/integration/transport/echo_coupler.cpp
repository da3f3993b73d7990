// Test coupler for the transport: drives the echo participants through explicit or implicit
// windows (both participants started before either is finished, as a parallel scheme does),
// checks every returned value against echo = 2 x + t1, round-trips a checkpoint and restore,
// and stops them. Exits 0 only if every check passed.
//   --participants=a,b --windows=W --points=N [--vary] [--implicit] [--checkpoint-dir=DIR]
//   [--die-at-window=K] (the coupler SIGKILLs itself at window K)
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/peer_link.hpp"

namespace {
std::string arg_value(int argc, char** argv, const std::string& key, const std::string& fallback) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == key) return "1";
    if (a.rfind(key + "=", 0) == 0) return a.substr(key.size() + 1);
  }
  return fallback;
}

double x_value(std::int64_t id, std::uint64_t window, int d) {
  return 0.5 * static_cast<double>(id) + static_cast<double>(window) + 0.25 * d;
}

int run(int argc, char** argv) {
  fsi::TransportOptions options;
  options.name = "coupler";
  options.apply_environment();
  options.apply_args(argc, argv);
  std::vector<std::string> names;
  {
    std::stringstream ss(arg_value(argc, argv, "--participants", "a"));
    for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
  }
  const long windows = std::stol(arg_value(argc, argv, "--windows", "5"));
  const long points = std::stol(arg_value(argc, argv, "--points", "10"));
  const bool vary = arg_value(argc, argv, "--vary", "0") == "1";
  const bool implicit = arg_value(argc, argv, "--implicit", "0") == "1";
  const long die_at = std::stol(arg_value(argc, argv, "--die-at-window", "-1"));
  const std::string ckpt = arg_value(argc, argv, "--checkpoint-dir", "");

  auto transport = fsi::CouplerTransport::bootstrap(options);
  fsi::CouplingInfo info;
  info.scheme = implicit ? "parallel-implicit" : "parallel-explicit";
  info.window = 0.1;
  info.t_end = 0.1 * static_cast<double>(windows);
  transport.register_participants(names, info);
  std::printf("coupler: %s launch, %zu participants registered\n",
              fsi::to_string(transport.launch_mode()).c_str(), names.size());

  const std::vector<fsi::FieldSpec> send_fields = {{"echo", 3}, {"rank", 1}};
  fsi::InterfaceData incoming({{"x", 3}}), outgoing;
  long failures = 0;
  const auto t_start = std::chrono::steady_clock::now();
  try {
    for (long w = 0; w < windows; ++w) {
      if (w == die_at) std::raise(SIGKILL);
      const std::size_t n = static_cast<std::size_t>(points + (vary ? w % 3 : 0));
      incoming.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        incoming.ids()[i] = static_cast<std::int64_t>(i);
        for (int d = 0; d < 3; ++d)
          incoming.field(0)[3 * i + d] = x_value(static_cast<std::int64_t>(i), w, d);
      }
      incoming.time = 0.1 * w;
      const int iterations = implicit ? 2 : 1;
      for (int it = 0; it < iterations; ++it) {
        fsi::AdvanceCommand a;
        a.window = static_cast<std::uint64_t>(w);
        a.t0 = 0.1 * w;
        a.t1 = 0.1 * (w + 1);
        a.iteration = static_cast<std::uint32_t>(it);
        a.implicit = implicit;
        a.send_fields = send_fields;
        for (auto* peer : transport.peers()) peer->start_advance(a, incoming);
        for (auto* peer : transport.peers()) {
          const fsi::DoneReport done = peer->finish_advance(outgoing);
          std::vector<int> seen(n, 0);
          const auto echo = outgoing.field("echo");
          const auto rank = outgoing.field("rank");
          for (std::size_t k = 0; k < outgoing.size(); ++k) {
            const auto id = outgoing.ids()[k];
            if (id < 0 || static_cast<std::size_t>(id) >= n) {
              ++failures;
              continue;
            }
            seen[static_cast<std::size_t>(id)] += 1;
            for (int d = 0; d < 3; ++d)
              if (echo[3 * k + d] != 2.0 * x_value(id, w, d) + a.t1) ++failures;
            if (rank[k] < 0 || rank[k] >= peer->info().ranks) ++failures;
          }
          for (int s : seen)
            if (s != 1) ++failures;
          if (done.substeps != 1 || done.suggested_dt != 0.5) ++failures;
          if (implicit) {
            const double saves = done.metrics.at("saves");
            const double restores = done.metrics.at("restores");
            if (saves != static_cast<double>(w + 1) || restores != static_cast<double>(w + it))
              ++failures;
          }
        }
      }
    }
  } catch (const std::exception& e) {
    transport.abort_all(std::string("the coupler stops: ") + e.what());
    throw;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!ckpt.empty()) {
    for (auto* peer : transport.peers())
      peer->start_checkpoint(static_cast<std::uint64_t>(windows), ckpt);
    for (auto* peer : transport.peers()) peer->finish();
    for (auto* peer : transport.peers()) peer->start_restore(ckpt);
    for (auto* peer : transport.peers()) peer->finish();
  }
  transport.stop_all("end of test");
  std::printf("coupler: %ld windows x %zu participants in %.3f s, %ld failed checks\n", windows,
              names.size(), seconds, failures);
  if (failures) std::printf("coupler: FAILED\n");
  return failures ? 1 : 0;
}
}  // namespace

int main(int argc, char** argv) {
  fsi::MpiSession mpi(argc, argv);
  try {
    const int status = run(argc, argv);
    return status;
  } catch (const fsi::PeerFailure& e) {
    fsi::exit_without_finalize(std::string("coupler: ") + e.what(), 3);
  } catch (const fsi::BlowUpError& e) {
    fsi::exit_without_finalize(std::string("coupler: blow-up: ") + e.what(), 4);
  } catch (const std::exception& e) {
    fsi::exit_without_finalize(std::string("coupler: ") + e.what(), 2);
  }
}
