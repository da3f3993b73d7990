#include "fsi/control_channel.hpp"

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>
#include <zmq.hpp>

#include "fsi/commands.hpp"
#include "fsi/error.hpp"
#include "messages.hpp"

namespace fsi {

namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Debian's cppzmq 4.9 routing ids are arbitrary bytes; show them printable in logs.
std::string printable(const std::string& id) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : id) {
    out += hex[c >> 4];
    out += hex[c & 15];
  }
  return out;
}
}  // namespace

std::string default_endpoint(const std::filesystem::path& run_dir) {
  return "ipc://" + std::filesystem::absolute(run_dir / "control.sock").string();
}

std::string socket_address(const std::string& endpoint) {
  static constexpr std::size_t kMaxPath = 100;  // sun_path holds 108 bytes
  const std::string prefix = "ipc://";
  if (endpoint.rfind(prefix, 0) != 0 || endpoint.size() - prefix.size() <= kMaxPath ||
      endpoint.compare(prefix.size(), 1, "@") == 0)
    return endpoint;
  // FNV-1a 64 of the path: the same name on both sides, whatever the build.
  std::uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : endpoint.substr(prefix.size())) hash = (hash ^ c) * 1099511628211ull;
  char name[32];
  std::snprintf(name, sizeof name, "@fsi-%016llx", static_cast<unsigned long long>(hash));
  return prefix + name;
}

void require_local_endpoint(const std::string& endpoint) {
  if (endpoint.rfind("ipc://", 0) == 0 && endpoint.size() > 6) return;
  for (const char* prefix : {"tcp://127.0.0.1:", "tcp://localhost:", "tcp://[::1]:"}) {
    const std::string p = prefix;
    if (endpoint.rfind(p, 0) == 0 && endpoint.size() > p.size()) return;
  }
  throw UserError("control endpoint '" + endpoint +
                  "' is not local: use ipc://PATH or tcp://127.0.0.1:PORT (the control plane "
                  "is never exposed beyond this machine)");
}

std::string envelope_problem(const v1::Envelope& e, const std::string& run_token,
                             std::uint64_t last_seq, bool check_token) {
  if (e.protocol_version() != kProtocolVersion)
    return "protocol version " + std::to_string(e.protocol_version()) + ", expected " +
           std::to_string(kProtocolVersion);
  if (e.body_case() == v1::Envelope::BODY_NOT_SET) return "message without a body";
  if (check_token && e.run_token() != run_token)
    return "wrong run token '" + e.run_token() + "' (this run's token differs)";
  if (e.seq() <= last_seq)
    return "sequence number " + std::to_string(e.seq()) + " after " + std::to_string(last_seq);
  return "";
}

struct PeerState {
  std::uint64_t seq_out = 0;
  std::uint64_t seq_in = 0;
  Clock::time_point last_seen = Clock::now();
  bool watched = false;
  std::string closed;  // why the connection is known to be gone ("" while it may be alive)
};

struct ControlChannel::Impl {
  ChannelOptions options;
  std::string endpoint;
  bool router = false;
  zmq::context_t context{1};
  zmq::socket_t socket;
  zmq::socket_t wake_send;  // main thread
  zmq::socket_t wake_recv;  // I/O thread
  zmq::socket_t monitor;    // I/O thread, participant side: connection events of `socket`

  mutable std::mutex mutex;
  std::condition_variable arrived;
  std::deque<Received> inbox;
  std::deque<std::tuple<PeerId, v1::Envelope, bool>> outbox;
  std::map<PeerId, PeerState> peers;
  bool stopping = false;
  bool guarded = false;
  PeerId guard_peer;
  std::string guard_peer_name, guard_what;
  std::thread io;

  void log(const std::string& text) const {
    std::fprintf(stderr, "fsi[%s]: %s\n", options.self_name.c_str(), text.c_str());
    std::fflush(stderr);
  }

  void start() {
    socket.set(zmq::sockopt::linger, 2000);  // flush a final Done, never hang longer
    wake_recv = zmq::socket_t(context, zmq::socket_type::pair);
    wake_send = zmq::socket_t(context, zmq::socket_type::pair);
    const std::string inproc = "inproc://wake";
    wake_recv.bind(inproc);
    wake_send.connect(inproc);
    // A connection closes the moment the peer process ends (the kernel closes its socket).
    // DEALER: its only peer is the coupler, which is then gone at once. ROUTER: the event does
    // not say which peer, so it triggers an immediate heartbeat round; sending to a vanished
    // peer fails with EHOSTUNREACH (ZMQ_ROUTER_MANDATORY), which names it.
    const std::string monitor_endpoint = "inproc://monitor";
    if (zmq_socket_monitor(socket.handle(), monitor_endpoint.c_str(), ZMQ_EVENT_DISCONNECTED) ==
        0) {
      monitor = zmq::socket_t(context, zmq::socket_type::pair);
      monitor.connect(monitor_endpoint);
    }
    io = std::thread([this] { run(); });
  }

  void wake() { wake_send.send(zmq::message_t(), zmq::send_flags::dontwait); }

  void deliver(const PeerId& peer, const void* data, std::size_t size) {
    Received r;
    r.peer = peer;
    if (!r.envelope.ParseFromArray(data, static_cast<int>(size))) {
      r.problem = "not a protobuf Envelope (" + std::to_string(size) + " bytes)";
    } else {
      std::lock_guard lock(mutex);
      auto& state = peers[peer];
      r.problem =
          envelope_problem(r.envelope, options.run_token, state.seq_in, !r.envelope.has_error());
      if (r.problem.empty()) {
        state.seq_in = r.envelope.seq();
        state.last_seen = Clock::now();
        if (r.envelope.has_heartbeat()) return;
      }
    }
    {
      std::lock_guard lock(mutex);
      inbox.push_back(std::move(r));
    }
    arrived.notify_all();
  }

  void drain_socket() {
    for (;;) {
      zmq::message_t first;
      if (!socket.recv(first, zmq::recv_flags::dontwait)) return;
      if (!router) {
        if (first.more()) {  // a DEALER expects single-frame messages
          zmq::message_t rest;
          while (socket.get(zmq::sockopt::rcvmore) && socket.recv(rest)) {
          }
          deliver(kCoupler, "", 0);
          continue;
        }
        deliver(kCoupler, first.data(), first.size());
        continue;
      }
      const PeerId peer(static_cast<const char*>(first.data()), first.size());
      std::vector<zmq::message_t> frames;
      while (socket.get(zmq::sockopt::rcvmore)) {
        zmq::message_t part;
        if (!socket.recv(part)) break;
        frames.push_back(std::move(part));
      }
      if (frames.size() != 1) {
        deliver(peer, "", 0);
        continue;
      }
      deliver(peer, frames[0].data(), frames[0].size());
    }
  }

  // Returns true if a connection closed (ROUTER: probe the peers soon).
  bool drain_monitor() {
    bool any = false;
    for (;;) {
      zmq::message_t event, address;
      if (!monitor.recv(event, zmq::recv_flags::dontwait)) return any;
      if (event.more()) (void)monitor.recv(address);
      any = true;
      if (router) continue;
      {
        std::lock_guard lock(mutex);
        auto& state = peers[kCoupler];
        if (state.closed.empty())
          state.closed = "the control connection closed (the coupler process ended)";
      }
      arrived.notify_all();
    }
  }

  // Called on the I/O thread only.
  void transmit(const PeerId& peer, v1::Envelope& envelope, bool with_token) {
    {
      std::lock_guard lock(mutex);
      envelope.set_seq(++peers[peer].seq_out);
    }
    envelope.set_protocol_version(kProtocolVersion);
    envelope.set_run_token(with_token ? options.run_token : "");
    const std::string bytes = envelope.SerializeAsString();
    try {
      if (router) {
        socket.send(zmq::buffer(peer), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
      }
      if (!socket.send(zmq::buffer(bytes), zmq::send_flags::dontwait))
        log(std::string("control queue full: dropped ") + messages::body_name(envelope));
    } catch (const zmq::error_t& e) {
      if (router && e.num() == EHOSTUNREACH) {
        {
          std::lock_guard lock(mutex);
          auto& state = peers[peer];
          if (state.watched && state.closed.empty())
            state.closed = "its control connection closed (the process ended)";
        }
        arrived.notify_all();
      }
      if (!envelope.has_heartbeat())
        log(std::string("could not send ") + messages::body_name(envelope) + " to " +
            (router ? "peer " + printable(peer) : "the coupler") + ": " + e.what());
    }
  }

  void check_guard() {
    std::unique_lock lock(mutex);
    if (!guarded) return;
    const auto it = peers.find(guard_peer);
    if (it == peers.end()) return;
    const double silent = seconds_since(it->second.last_seen);
    if (silent <= options.peer_timeout_s && it->second.closed.empty()) return;
    const std::string text =
        guard_peer_name +
        (it->second.closed.empty() ? " went silent for " + std::to_string(silent) + " s"
                                   : " is gone (" + it->second.closed + ")") +
        " while " + guard_what + ": it died or hangs; ending this process (status " +
        std::to_string(kPeerLostExitCode) + ")";
    std::vector<PeerId> others;
    for (const auto& [id, state] : peers)
      if (state.watched && id != guard_peer) others.push_back(id);
    lock.unlock();
    log(text);
    // Tell the other peers why this process ends, so they stop at once instead of waiting
    // for their own timeout; give ZeroMQ a moment to deliver before the hard exit.
    for (const auto& id : others) {
      v1::Envelope e;
      e.mutable_error()->set_message(options.self_name + " ends: " + text);
      e.mutable_error()->set_kind(v1::Error::KIND_INTERNAL);
      transmit(id, e, true);
    }
    if (!others.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::_Exit(kPeerLostExitCode);
  }

  void run() {
    zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLIN, 0},
                               {wake_recv.handle(), 0, ZMQ_POLLIN, 0},
                               {monitor.handle(), 0, ZMQ_POLLIN, 0}};
    const int item_count = monitor ? 3 : 2;
    const auto interval = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(options.heartbeat_interval_s));
    auto next_heartbeat = Clock::now();
    for (;;) {
      try {
        zmq::poll(items, item_count, std::chrono::milliseconds(100));
        if (item_count == 3 && (items[2].revents & ZMQ_POLLIN) && drain_monitor())
          next_heartbeat = std::min(next_heartbeat, Clock::now() + std::chrono::milliseconds(20));
        if (items[0].revents & ZMQ_POLLIN) drain_socket();
        if (items[1].revents & ZMQ_POLLIN) {
          zmq::message_t m;
          while (wake_recv.recv(m, zmq::recv_flags::dontwait)) {
          }
        }
        bool stop_now = false;
        for (;;) {
          std::tuple<PeerId, v1::Envelope, bool> item;
          {
            std::lock_guard lock(mutex);
            if (outbox.empty()) {
              stop_now = stopping;
              break;
            }
            item = std::move(outbox.front());
            outbox.pop_front();
          }
          transmit(std::get<0>(item), std::get<1>(item), std::get<2>(item));
        }
        if (stop_now) return;
        if (Clock::now() >= next_heartbeat) {
          next_heartbeat = Clock::now() + interval;
          std::vector<PeerId> targets;
          {
            std::lock_guard lock(mutex);
            for (const auto& [id, state] : peers)
              if (state.watched) targets.push_back(id);
          }
          for (const auto& id : targets) {
            v1::Envelope hb;
            hb.mutable_heartbeat();
            transmit(id, hb, true);
          }
        }
        check_guard();
      } catch (const zmq::error_t& e) {
        log(std::string("control channel I/O error: ") + e.what());
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
  }

  void shutdown() {
    if (io.joinable()) {
      {
        std::lock_guard lock(mutex);
        stopping = true;
      }
      wake();
      io.join();
    }
  }
};

ControlChannel::ControlChannel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ControlChannel::ControlChannel(ControlChannel&&) noexcept = default;
ControlChannel& ControlChannel::operator=(ControlChannel&&) noexcept = default;
ControlChannel::~ControlChannel() {
  if (impl_) impl_->shutdown();
}

ControlChannel ControlChannel::bind(const std::string& endpoint, const ChannelOptions& options) {
  require_local_endpoint(endpoint);
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->router = true;
  impl->socket = zmq::socket_t(impl->context, zmq::socket_type::router);
  impl->socket.set(zmq::sockopt::router_mandatory, 1);
  try {
    impl->socket.bind(socket_address(endpoint));
  } catch (const zmq::error_t& e) {
    throw UserError("cannot bind the control endpoint '" + endpoint + "': " + e.what() +
                    " (is another coupler running with the same run directory or port?)");
  }
  // The endpoint as given (what participants are told), with a "*" port resolved.
  impl->endpoint = endpoint.rfind("ipc://", 0) == 0 ? endpoint
                                                    : impl->socket.get(zmq::sockopt::last_endpoint);
  impl->start();
  return ControlChannel(std::move(impl));
}

ControlChannel ControlChannel::connect(const std::string& endpoint, const ChannelOptions& options) {
  require_local_endpoint(endpoint);
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->endpoint = endpoint;
  impl->socket = zmq::socket_t(impl->context, zmq::socket_type::dealer);
  try {
    impl->socket.connect(socket_address(endpoint));
  } catch (const zmq::error_t& e) {
    throw UserError("cannot connect to the control endpoint '" + endpoint + "': " + e.what());
  }
  impl->peers[kCoupler].watched = true;
  impl->start();
  return ControlChannel(std::move(impl));
}

const std::string& ControlChannel::endpoint() const { return impl_->endpoint; }
const ChannelOptions& ControlChannel::options() const { return impl_->options; }

void ControlChannel::send(const PeerId& peer, v1::Envelope envelope, bool with_token) {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->outbox.emplace_back(peer, std::move(envelope), with_token);
  }
  impl_->wake();
}

std::optional<Received> ControlChannel::receive(const PeerId& peer,
                                                std::chrono::milliseconds timeout,
                                                const std::string& what) {
  const auto deadline = Clock::now() + timeout;
  std::unique_lock lock(impl_->mutex);
  for (;;) {
    for (auto it = impl_->inbox.begin(); it != impl_->inbox.end(); ++it) {
      if (peer.empty() || it->peer == peer) {
        Received r = std::move(*it);
        impl_->inbox.erase(it);
        return r;
      }
    }
    auto wake_at = deadline;
    if (!peer.empty()) {
      const auto p = impl_->peers.find(peer);
      if (p != impl_->peers.end() && p->second.watched) {
        if (!p->second.closed.empty())
          throw PeerFailure(p->second.closed + " while waiting for " + what);
        const double silent = seconds_since(p->second.last_seen);
        if (silent > impl_->options.peer_timeout_s)
          throw PeerFailure("no message for " + std::to_string(silent) + " s (peer timeout " +
                            std::to_string(impl_->options.peer_timeout_s) +
                            " s) while waiting for " + what);
        wake_at = std::min(wake_at, Clock::now() + std::chrono::milliseconds(200));
      }
    }
    if (Clock::now() >= deadline) return std::nullopt;
    impl_->arrived.wait_until(lock, wake_at);
  }
}

Received ControlChannel::receive_from(const PeerId& peer, const std::string& peer_name,
                                      const std::string& what) {
  for (;;) {
    try {
      if (auto r = receive(peer, std::chrono::hours(24), what)) return std::move(*r);
    } catch (const PeerFailure& e) {
      throw PeerFailure(peer_name + " died or hangs: " + e.what());
    }
  }
}

void ControlChannel::watch(const PeerId& peer) {
  std::lock_guard lock(impl_->mutex);
  auto& state = impl_->peers[peer];
  state.watched = true;
  state.last_seen = Clock::now();
}

void ControlChannel::unwatch(const PeerId& peer) {
  std::lock_guard lock(impl_->mutex);
  impl_->peers[peer].watched = false;
}

std::string ControlChannel::gone(const PeerId& peer) const {
  std::lock_guard lock(impl_->mutex);
  const auto it = impl_->peers.find(peer);
  return it == impl_->peers.end() || !it->second.watched ? std::string() : it->second.closed;
}

double ControlChannel::silence_s(const PeerId& peer) const {
  std::lock_guard lock(impl_->mutex);
  const auto it = impl_->peers.find(peer);
  if (it == impl_->peers.end() || !it->second.watched) return 0.0;
  return seconds_since(it->second.last_seen);
}

ControlChannel::Guard::Guard(ControlChannel& channel, const PeerId& peer,
                             const std::string& peer_name, const std::string& what)
    : channel_(channel) {
  std::lock_guard lock(channel_.impl_->mutex);
  auto& impl = *channel_.impl_;
  impl.guarded = true;
  impl.guard_peer = peer;
  impl.guard_peer_name = peer_name;
  impl.guard_what = what;
}

ControlChannel::Guard::~Guard() {
  std::lock_guard lock(channel_.impl_->mutex);
  channel_.impl_->guarded = false;
}

}  // namespace fsi
