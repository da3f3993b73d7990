#include "fsi/bootstrap.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>

#include "fsi/error.hpp"

namespace fsi {

LaunchMode parse_launch_mode(const std::string& text) {
  if (text == "auto" || text.empty()) return LaunchMode::Auto;
  if (text == "mpmd") return LaunchMode::Mpmd;
  if (text == "separate") return LaunchMode::Separate;
  if (text == "standalone") return LaunchMode::Standalone;
  throw UserError("unknown launch mode '" + text + "' (use auto, mpmd, separate or standalone)");
}

std::string to_string(LaunchMode mode) {
  switch (mode) {
    case LaunchMode::Auto:
      return "auto";
    case LaunchMode::Mpmd:
      return "mpmd";
    case LaunchMode::Separate:
      return "separate";
    case LaunchMode::Standalone:
      return "standalone";
  }
  return "auto";
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  // A peer that dies leaves broken sockets behind (Open MPI's TCP links to a separately
  // launched job): writing to them must fail with EPIPE, not kill this process with SIGPIPE,
  // so the failure is reported by the liveness checks with a clear message.
  std::signal(SIGPIPE, SIG_IGN);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void exit_without_finalize(const std::string& message, int status) {
  std::fflush(stdout);
  std::fprintf(stderr, "%s\n", message.c_str());
  std::fflush(stderr);
  std::_Exit(status);
}

namespace {
double parse_seconds(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(v > 0.0))
    throw UserError(key + "='" + text + "' is not a positive number of seconds");
  return v;
}
}  // namespace

void TransportOptions::apply_environment() {
  auto get = [](const char* key) -> const char* { return std::getenv(key); };
  if (const char* v = get("FSI_ENDPOINT")) endpoint = v;
  if (const char* v = get("FSI_RUN_TOKEN")) run_token = v;
  if (const char* v = get("FSI_LAUNCH")) launch = parse_launch_mode(v);
  if (const char* v = get("FSI_PEER_TIMEOUT"))
    peer_timeout_s = parse_seconds("FSI_PEER_TIMEOUT", v);
  if (const char* v = get("FSI_HEARTBEAT"))
    heartbeat_interval_s = parse_seconds("FSI_HEARTBEAT", v);
  if (const char* v = get("FSI_REGISTRATION_TIMEOUT"))
    registration_timeout_s = parse_seconds("FSI_REGISTRATION_TIMEOUT", v);
}

void TransportOptions::apply_args(int& argc, char** argv) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* flag) -> const char* {
      const std::size_t n = std::strlen(flag);
      if (arg.size() > n && arg.compare(0, n, flag) == 0 && arg[n] == '=') return argv[i] + n + 1;
      return nullptr;
    };
    if (const char* v = value("--fsi-endpoint")) {
      endpoint = v;
    } else if (const char* v2 = value("--fsi-token")) {
      run_token = v2;
    } else if (const char* v3 = value("--fsi-launch")) {
      launch = parse_launch_mode(v3);
    } else if (const char* v4 = value("--fsi-peer-timeout")) {
      peer_timeout_s = parse_seconds("--fsi-peer-timeout", v4);
    } else if (const char* v5 = value("--fsi-name")) {
      name = v5;
    } else {
      argv[out++] = argv[i];
    }
  }
  argv[out] = nullptr;
  argc = out;
}

WorldLayout discover_world(bool is_coupler) {
  WorldLayout layout;
  int* appnum_attr = nullptr;
  int flag = 0;
  MPI_Comm_get_attr(MPI_COMM_WORLD, MPI_APPNUM, &appnum_attr, &flag);
  layout.appnum = flag && appnum_attr ? *appnum_attr : 0;
  int world_rank = 0;
  int world_size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_size);
  const int mine[2] = {layout.appnum, is_coupler ? 1 : 0};
  std::vector<int> all(2 * static_cast<std::size_t>(world_size));
  MPI_Allgather(mine, 2, MPI_INT, all.data(), 2, MPI_INT, MPI_COMM_WORLD);
  for (int r = 0; r < world_size; ++r)
    if (all[2 * r] != layout.appnum) layout.mpmd = true;
  if (!layout.mpmd) {
    MPI_Comm_dup(MPI_COMM_WORLD, &layout.local);
    return layout;
  }
  MPI_Comm_split(MPI_COMM_WORLD, layout.appnum, world_rank, &layout.local);
  std::map<int, int> leaders;  // appnum -> lowest world rank
  std::set<int> coupler_apps;
  for (int r = 0; r < world_size; ++r) {
    const int app = all[2 * r];
    if (!leaders.count(app)) leaders[app] = r;
    if (all[2 * r + 1]) coupler_apps.insert(app);
  }
  if (coupler_apps.size() != 1)
    throw UserError("an MPMD launch needs exactly one coupler program (found " +
                    std::to_string(coupler_apps.size()) +
                    "): mpirun -np 1 fsi-coupler SCENE : -np N fsi-fluid SCENE : ...");
  const int coupler_app = *coupler_apps.begin();
  layout.coupler_leader = leaders[coupler_app];
  for (const auto& [app, leader] : leaders)
    if (app != coupler_app) layout.participant_leaders[app] = leader;
  return layout;
}

namespace {
void bcast_string(std::string& s, int root, MPI_Comm comm) {
  long long n = static_cast<long long>(s.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, root, comm);
  s.resize(static_cast<std::size_t>(n));
  MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, comm);
}
}  // namespace

void mpmd_share_endpoint(const WorldLayout& layout, std::string& endpoint, std::string& run_token) {
  FSI_ASSERT(layout.mpmd);
  bcast_string(endpoint, layout.coupler_leader, MPI_COMM_WORLD);
  bcast_string(run_token, layout.coupler_leader, MPI_COMM_WORLD);
}

std::map<int, MPI_Comm> mpmd_intercomms_to_participants(const WorldLayout& layout) {
  std::map<int, MPI_Comm> comms;
  for (const auto& [app, leader] : layout.participant_leaders) {
    MPI_Comm inter = MPI_COMM_NULL;
    MPI_Intercomm_create(layout.local, 0, MPI_COMM_WORLD, leader, app, &inter);
    comms[app] = inter;
  }
  return comms;
}

MPI_Comm mpmd_intercomm_to_coupler(const WorldLayout& layout) {
  MPI_Comm inter = MPI_COMM_NULL;
  MPI_Intercomm_create(layout.local, 0, MPI_COMM_WORLD, layout.coupler_leader, layout.appnum,
                       &inter);
  return inter;
}

namespace {
const char* kPortHint =
    " (separately started programs need a running `ompi-server --no-daemonize -r FILE` and "
    "`mpirun --ompi-server file:FILE` for every program; `./fsi run --launch separate` does "
    "that)";

std::string mpi_error_text(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(code, text, &len);
  return std::string(text, static_cast<std::size_t>(len));
}
}  // namespace

MpiPort::MpiPort() {
  char port[MPI_MAX_PORT_NAME] = {};
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  const int rc = MPI_Open_port(MPI_INFO_NULL, port);
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
  if (rc != MPI_SUCCESS) throw UserError("MPI_Open_port failed: " + mpi_error_text(rc) + kPortHint);
  name_ = port;
}

MpiPort::~MpiPort() {
  if (!name_.empty()) MPI_Close_port(name_.data());
}

MPI_Comm MpiPort::accept(MPI_Comm local) {
  MPI_Comm inter = MPI_COMM_NULL;
  MPI_Comm_set_errhandler(local, MPI_ERRORS_RETURN);
  const int rc = MPI_Comm_accept(name_.c_str(), MPI_INFO_NULL, 0, local, &inter);
  MPI_Comm_set_errhandler(local, MPI_ERRORS_ARE_FATAL);
  if (rc != MPI_SUCCESS)
    throw UserError("MPI_Comm_accept failed: " + mpi_error_text(rc) + kPortHint);
  return inter;
}

MPI_Comm connect_port(const std::string& port_name, MPI_Comm local) {
  MPI_Comm inter = MPI_COMM_NULL;
  MPI_Comm_set_errhandler(local, MPI_ERRORS_RETURN);
  const int rc = MPI_Comm_connect(port_name.c_str(), MPI_INFO_NULL, 0, local, &inter);
  MPI_Comm_set_errhandler(local, MPI_ERRORS_ARE_FATAL);
  if (rc != MPI_SUCCESS)
    throw UserError("MPI_Comm_connect to '" + port_name + "' failed: " + mpi_error_text(rc) +
                    kPortHint);
  return inter;
}

}  // namespace fsi
