#pragma once
// Control plane: protobuf Envelopes over ZeroMQ. The coupler binds a ROUTER, each participant's
// rank 0 connects a DEALER. A background I/O thread owns the socket: it sends Heartbeat to every
// watched peer each heartbeat_interval_s, records when each peer was last heard of, validates
// every incoming Envelope (version, token, sequence) and queues the rest for the main thread.
// The main thread blocks on a condition variable (no busy waiting). A peer silent for longer
// than peer_timeout_s counts as dead: receive() then throws fsi::PeerFailure, and a Guard (held
// around blocking MPI calls that need that peer) makes the I/O thread end the process with
// kPeerLostExitCode, because an MPI call on a dead peer can hang forever.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "fsi/exit_status.hpp"
#include "fsi/v1/control.pb.h"

namespace fsi {

// Exit status of a process ended by the watchdog (a peer died while we were in MPI with it).
inline constexpr int kPeerLostExitCode = exit_code(ExitStatus::DeadPeer);

struct ChannelOptions {
  double heartbeat_interval_s = 1.0;
  double peer_timeout_s = 6.0;    // < 10 s so a dead peer is noticed and reported within 10 s
  std::string run_token;          // put into every Envelope sent; required in every one received
  std::string self_name = "fsi";  // prefix of log lines on stderr ("coupler", "fluid")
};

// ZeroMQ routing id of a peer on the coupler's ROUTER; the participant side uses kCoupler.
using PeerId = std::string;
inline const PeerId kCoupler = "coupler";

struct Received {
  PeerId peer;
  v1::Envelope envelope;
  // Empty if the message is valid. Otherwise what is wrong ("not a protobuf Envelope (12
  // bytes)", "protocol version 7, expected 1", "wrong run token", "sequence 4 after 9"); the
  // envelope is then whatever could be parsed.
  std::string problem;
};

// "ipc://<run_dir>/control.sock".
std::string default_endpoint(const std::filesystem::path& run_dir);
// The address actually bound / connected for an endpoint: the endpoint itself, except an ipc
// path too long for a Unix socket (> 100 characters), which maps to a Linux abstract socket
// "ipc://@fsi-<64-bit hash of the path>" (both sides compute the same name).
std::string socket_address(const std::string& endpoint);
// Throws UserError unless the endpoint is ipc://..., tcp://127.0.0.1:..., tcp://localhost:...
// or tcp://[::1]:... (the control plane is never exposed beyond the machine by default).
void require_local_endpoint(const std::string& endpoint);

// Checks an envelope against what this side expects; "" if valid. `last_seq` is the last
// sequence number accepted from the same peer (0 = none yet). `check_token` false for Error
// replies (a coupler answering a bad Hello does not reveal the token).
std::string envelope_problem(const v1::Envelope& envelope, const std::string& run_token,
                             std::uint64_t last_seq, bool check_token = true);

class ControlChannel {
 public:
  // Coupler: binds a ROUTER. "tcp://127.0.0.1:*" picks a free port (see endpoint()).
  static ControlChannel bind(const std::string& endpoint, const ChannelOptions& options);
  // Participant rank 0: connects a DEALER (the coupler may bind later; ZeroMQ retries).
  static ControlChannel connect(const std::string& endpoint, const ChannelOptions& options);

  ControlChannel(ControlChannel&&) noexcept;
  ControlChannel& operator=(ControlChannel&&) noexcept;
  ~ControlChannel();  // stops the I/O thread, closes the socket (linger 0)

  // The resolved endpoint (with the port chosen for "*").
  const std::string& endpoint() const;
  const ChannelOptions& options() const;

  // Queues `envelope` for `peer` (kCoupler on the participant side). The I/O thread fills in
  // protocol_version, run_token (unless with_token is false) and seq.
  void send(const PeerId& peer, v1::Envelope envelope, bool with_token = true);

  // Next queued message from `peer` (or from anyone if peer is empty), waiting at most
  // `timeout`. Heartbeats are never returned. Throws PeerFailure when the peer is watched and
  // has been silent for longer than peer_timeout_s (`what` says what we were waiting for, for
  // the message).
  std::optional<Received> receive(const PeerId& peer, std::chrono::milliseconds timeout,
                                  const std::string& what = "a message");
  // Like receive() for a watched peer, but waits until a message arrives or the peer is dead.
  Received receive_from(const PeerId& peer, const std::string& peer_name, const std::string& what);

  // Watched peers get heartbeats and are checked for silence (the participant watches
  // kCoupler from the start; the coupler watches a participant once it has welcomed it).
  void watch(const PeerId& peer);
  void unwatch(const PeerId& peer);
  // Seconds since the last valid message from `peer` (0 if never watched).
  double silence_s(const PeerId& peer) const;
  // Why a watched peer is known to be gone (its connection closed), or "".
  std::string gone(const PeerId& peer) const;

  // While a Guard is alive, if `peer` goes silent for peer_timeout_s the I/O thread prints
  // "fsi: <name>: <peer_name> went silent ... while <what>" and calls std::_Exit(75).
  class Guard {
   public:
    Guard(ControlChannel& channel, const PeerId& peer, const std::string& peer_name,
          const std::string& what);
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
    ~Guard();

   private:
    ControlChannel& channel_;
  };

  struct Impl;

 private:
  explicit ControlChannel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsi
