// A tiny participant for the transport tests: answers every Advance with echo = 2 x + t1 for
// the points it owns (point i belongs to rank i % size), plus a scalar field "rank".
//   --mode=replicated|by-id   how it receives (by-id needs --points=N: ids 0..N-1)
//   --die-at-window=K         rank 0 kills itself (SIGKILL) when Advance window K arrives
//   --hang-at-window=K --pid-file=F   rank 0 writes its pid to F and stops itself (SIGSTOP)
//   --blow-up-at-window=K     all ranks report Error(KIND_BLOW_UP) for window K and exit 5
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/participant.hpp"

namespace {
std::string arg_value(int argc, char** argv, const std::string& key, const std::string& fallback) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(key + "=", 0) == 0) return a.substr(key.size() + 1);
  }
  return fallback;
}

int run(int argc, char** argv) {
  fsi::TransportOptions options;
  options.role = "echo";
  options.capabilities = {"implicit", "checkpoint", "by-id"};
  options.apply_environment();
  options.apply_args(argc, argv);
  const std::string mode = arg_value(argc, argv, "--mode", "replicated");
  const long die_at = std::stol(arg_value(argc, argv, "--die-at-window", "-1"));
  const long points = std::stol(arg_value(argc, argv, "--points", "0"));
  const long hang_at = std::stol(arg_value(argc, argv, "--hang-at-window", "-1"));
  const std::string pid_file = arg_value(argc, argv, "--pid-file", "");
  const long blow_up_at = std::stol(arg_value(argc, argv, "--blow-up-at-window", "-1"));
  auto p = fsi::Participant::bootstrap(options);
  if (!p.coupled()) {
    if (p.rank() == 0) std::printf("echo %s: standalone, nothing to do\n", options.name.c_str());
    return 0;
  }
  const int rank = p.rank();
  const int size = p.size();
  std::vector<std::int64_t> owned;
  for (long i = rank; i < points; i += size) owned.push_back(i);
  fsi::InterfaceData in, out;
  double saves = 0, restores = 0, windows = 0;
  for (;;) {
    const fsi::Command c = p.next_command();
    if (c.kind == fsi::CommandKind::Stop) {
      p.done({});
      break;
    }
    if (c.kind == fsi::CommandKind::Checkpoint || c.kind == fsi::CommandKind::Restore) {
      if (rank == 0 && c.kind == fsi::CommandKind::Checkpoint) {
        std::ofstream(c.directory + "/" + options.name + ".ckpt") << windows << "\n";
      }
      if (rank == 0 && c.kind == fsi::CommandKind::Restore) {
        std::ifstream(c.directory + "/" + options.name + ".ckpt") >> windows;
      }
      p.done({});
      continue;
    }
    const fsi::AdvanceCommand& a = c.advance;
    if (static_cast<long>(a.window) == die_at && rank == 0) std::raise(SIGKILL);
    if (static_cast<long>(a.window) == hang_at && rank == 0) {
      std::ofstream(pid_file) << ::getpid() << "\n";
      std::raise(SIGSTOP);  // a hung process: alive, connected, silent
    }
    if (static_cast<long>(a.window) == blow_up_at) {
      p.error("NaN in field 'echo' at window " + std::to_string(a.window), fsi::ErrorKind::BlowUp);
      if (rank == 0) std::printf("echo %s: reported a blow-up\n", options.name.c_str());
      return 5;
    }
    saves += a.must_save() ? 1 : 0;
    restores += a.must_restore() ? 1 : 0;
    if (mode == "by-id")
      p.receive_owned(owned, in);
    else
      p.receive(in);
    // Local part: in replicated mode the points i with i % size == rank of the received order.
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < in.size(); ++i)
      if (mode == "by-id" || static_cast<int>(i % static_cast<std::size_t>(size)) == rank)
        mine.push_back(i);
    out.set_fields(a.send_fields);
    out.resize(mine.size());
    out.time = a.t1;
    const auto x = in.field("x");
    auto echo = out.field("echo");
    auto r = out.field("rank");
    for (std::size_t k = 0; k < mine.size(); ++k) {
      out.ids()[k] = in.ids()[mine[k]];
      for (int d = 0; d < 3; ++d) echo[3 * k + d] = 2.0 * x[3 * mine[k] + d] + a.t1;
      r[k] = rank;
    }
    if (a.iteration == 0) windows += 1;
    fsi::DoneReport report;
    report.substeps = 1;
    report.suggested_dt = 0.5;
    report.metrics = {{"saves", saves}, {"restores", restores}, {"windows", windows}};
    p.done(report, out);
  }
  if (rank == 0) std::printf("echo %s: stopped after %g windows\n", options.name.c_str(), windows);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  fsi::MpiSession mpi(argc, argv);
  try {
    return run(argc, argv);
  } catch (const fsi::PeerFailure& e) {
    fsi::exit_without_finalize(std::string("echo: ") + e.what(), 3);
  } catch (const std::exception& e) {
    fsi::exit_without_finalize(std::string("echo: ") + e.what(), 2);
  }
}
