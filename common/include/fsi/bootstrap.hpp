#pragma once
// MPI start-up for both launch modes with the same binaries (DESIGN.md §2):
//  - MPMD: one `mpirun -np 1 fsi-coupler S : -np F fsi-fluid S : ...`. MPI_COMM_WORLD is split
//    by MPI_APPNUM; the coupler's leader broadcasts its control endpoint and run token over
//    MPI_COMM_WORLD; MPI_Intercomm_create joins the coupler group with each participant group
//    (tag = the participant's appnum).
//  - Separate: each program started by its own mpirun (all with --ompi-server file:URI). The
//    coupler opens an MPI port and hands its name out in Welcome; participants MPI_Comm_connect.
//  - Standalone: a participant started alone without a control endpoint runs on its own.
#include <mpi.h>

#include <map>
#include <string>
#include <vector>

namespace fsi {

enum class LaunchMode { Auto, Mpmd, Separate, Standalone };
LaunchMode parse_launch_mode(const std::string& text);  // "auto|mpmd|separate|standalone"
std::string to_string(LaunchMode mode);

// MPI_Init_thread (MPI_THREAD_FUNNELED: only the main thread calls MPI; the control channel's
// I/O thread never does) and MPI_Finalize.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  ~MpiSession();
};

// After a PeerFailure MPI_Finalize may hang (it synchronises with connected, dead peers):
// prints `message` to stderr and ends the process with `status` without finalising. In an MPMD
// launch mpirun then stops the other programs and exits non-zero.
[[noreturn]] void exit_without_finalize(const std::string& message, int status);

// Transport settings of one program. from_args() reads, in increasing priority, the
// environment (FSI_ENDPOINT, FSI_RUN_TOKEN, FSI_LAUNCH, FSI_PEER_TIMEOUT, FSI_HEARTBEAT,
// FSI_REGISTRATION_TIMEOUT) and the arguments --fsi-endpoint=URI --fsi-token=T
// --fsi-launch=MODE --fsi-peer-timeout=S --fsi-name=NAME (removed from argv).
struct TransportOptions {
  std::string name;  // participant name in the scene ("fluid"); "coupler" for the coupler
  std::string role;  // free text for Hello
  LaunchMode launch = LaunchMode::Auto;
  std::string endpoint;  // control endpoint; participants in MPMD may leave it empty
  std::string run_token;
  double heartbeat_interval_s = 1.0;
  double peer_timeout_s = 6.0;           // silence after which a peer counts as dead
  double registration_timeout_s = 60.0;  // coupler: all Hellos; participant: the Welcome
  std::vector<std::string> capabilities;

  void apply_environment();
  void apply_args(int& argc, char** argv);
};

// The program's place in MPI_COMM_WORLD. Collective over MPI_COMM_WORLD.
struct WorldLayout {
  bool mpmd = false;                       // more than one app context in MPI_COMM_WORLD
  int appnum = 0;                          // own MPI_APPNUM
  MPI_Comm local = MPI_COMM_NULL;          // own program's ranks (MPI_COMM_WORLD dup if not MPMD)
  int coupler_leader = -1;                 // world rank of the coupler's rank 0 (MPMD)
  std::map<int, int> participant_leaders;  // appnum -> world rank of its rank 0 (MPMD)
};
// `is_coupler` says which program this is. Throws UserError for an MPMD launch without exactly
// one coupler program.
WorldLayout discover_world(bool is_coupler);

// MPMD: the coupler leader's endpoint and token, broadcast over MPI_COMM_WORLD (collective;
// the coupler passes its values, participants receive them).
void mpmd_share_endpoint(const WorldLayout& layout, std::string& endpoint, std::string& run_token);

// MPMD: intercommunicators (collective with the peer groups). Coupler: one per participant
// appnum, created in increasing appnum order; participant: the one to the coupler.
std::map<int, MPI_Comm> mpmd_intercomms_to_participants(const WorldLayout& layout);
MPI_Comm mpmd_intercomm_to_coupler(const WorldLayout& layout);

// Separate launches: the coupler's open MPI port (needs ompi-server, see DESIGN.md §7).
class MpiPort {
 public:
  MpiPort();  // MPI_Open_port; throws UserError with the ompi-server hint on failure
  MpiPort(const MpiPort&) = delete;
  MpiPort& operator=(const MpiPort&) = delete;
  ~MpiPort();  // MPI_Close_port
  const std::string& name() const { return name_; }
  MPI_Comm accept(MPI_Comm local);  // collective over local, root 0

 private:
  std::string name_;
};
MPI_Comm connect_port(const std::string& port_name, MPI_Comm local);  // collective, root 0

}  // namespace fsi
