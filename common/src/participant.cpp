#include "fsi/participant.hpp"

#include <optional>

#include "data_plane.hpp"
#include "fsi/control_channel.hpp"
#include "fsi/error.hpp"
#include "fsi/exchange_memory.hpp"
#include "messages.hpp"

namespace fsi {

namespace {
// Group broadcast of a control message from rank 0: length, then bytes. Length -1 means
// "failure", and the bytes are the failure's message. Non-root ranks wait sleeping.
struct GroupMessage {
  bool failed = false;
  std::string bytes;
};

void broadcast(GroupMessage& m, MPI_Comm comm, int rank) {
  long long n = m.failed ? -static_cast<long long>(m.bytes.size()) - 1
                         : static_cast<long long>(m.bytes.size());
  // Ranks > 0 may wait here for a long time (the other participant computes): they sleep up to
  // 2 ms between tests. Rank 0 waits for them in the window's first collective, so each window
  // pays their wake-up; an idle rank costs ~1 % CPU. With 10 ms a two-rank participant's
  // window took ~15 ms more than a one-rank one's (bench_runtime's runtime_wake_us_2ranks;
  // bench/RESULTS.md, "wake-up latency").
  using std::chrono::microseconds;
  data_plane::bcast_sleeping(&n, 1, MPI_LONG_LONG, 0, comm, microseconds(50), microseconds(2000));
  if (rank != 0) {
    m.failed = n < 0;
    m.bytes.resize(static_cast<std::size_t>(n < 0 ? -n - 1 : n));
  }
  if (!m.bytes.empty())
    MPI_Bcast(m.bytes.data(), data_plane::mpi_count(m.bytes.size()), MPI_CHAR, 0, comm);
}
}  // namespace

struct Participant::Impl {
  TransportOptions options;
  LaunchMode mode = LaunchMode::Standalone;
  MPI_Comm local = MPI_COMM_NULL;
  MPI_Comm inter = MPI_COMM_NULL;
  int rank = 0;
  int size = 1;
  std::optional<ControlChannel> channel;  // rank 0 only
  CouplingInfo coupling;
  int index = -1;

  bool advance_pending = false;
  bool incoming_consumed = true;
  bool command_pending = false;
  bool stopped = false;
  v1::Envelope current;
  InterfaceData incoming_all;
  InterfaceData outgoing_all;
  IdSelection selection;
  std::vector<long long> counts_flags;
  std::vector<std::size_t> counts;
  std::vector<int> mpi_counts, mpi_displs;
  GroupMessage message;
  // The last arrays received from / sent to the coupler (every rank keeps what it received;
  // rank 0, the only sender, what it sent): arrays equal to them cross the link only as a flag.
  ExchangeMemory received, sent;

  std::string who() const { return "participant '" + options.name + "'"; }

  // Rank 0: wait for and validate the next message from the coupler. Returns a failure message
  // ("" if fine).
  std::string receive_command() {
    try {
      Received r = channel->receive_from(kCoupler, "the coupler", "the next command");
      if (!r.problem.empty()) return "the coupler sent an invalid message: " + r.problem;
      const auto& e = r.envelope;
      if (e.has_error()) return "the coupler reported an error: " + e.error().message();
      if (!(e.has_advance() || e.has_checkpoint() || e.has_restore() || e.has_stop()))
        return std::string("the coupler sent an unexpected ") + messages::body_name(e) + " while " +
               who() + " waited for a command";
      if (e.has_advance()) messages::check_header(e.advance().incoming(), "the coupler");
      message.failed = false;
      e.SerializeToString(&message.bytes);
      return "";
    } catch (const PeerFailure& f) {
      return f.what();
    }
  }

  void shape_incoming(InterfaceData& out) const {
    const auto& header = current.advance().incoming();
    const auto fields = messages::from_proto(header.fields());
    if (out.fields() != fields) out.set_fields(fields);
    out.resize(header.point_count());
    out.time = header.time();
  }

  // Collective: the incoming arrays of the current Advance, replicated on every rank.
  void receive_replicated(InterfaceData& out) {
    if (!advance_pending || incoming_consumed)
      throw UserError(who() + ": receive() called without a pending Advance (or twice)");
    shape_incoming(out);
    incoming_consumed = true;
    if (current.advance().incoming().unchanged()) {  // every rank has the Advance message
      received.recall(out, "the coupler");
      return;
    }
    if (rank == 0) {
      ControlChannel::Guard guard(*channel, kCoupler, "the coupler",
                                  "receiving interface data over MPI");
      data_plane::recv(out, inter, 0, data_plane::kTagToParticipantIds,
                       data_plane::kTagToParticipantValues);
    }
    if (size > 1) data_plane::bcast(out, 0, local);
    received.remember(out);
  }

  void send_done(v1::Envelope& reply) {
    if (rank == 0) channel->send(kCoupler, std::move(reply));
  }
};

Participant::Participant(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Participant::Participant(Participant&&) noexcept = default;
Participant& Participant::operator=(Participant&&) noexcept = default;

Participant::~Participant() {
  if (!impl_) return;
  if (impl_->inter != MPI_COMM_NULL && impl_->stopped) {
    if (impl_->mode == LaunchMode::Separate)
      MPI_Comm_disconnect(&impl_->inter);
    else
      MPI_Comm_free(&impl_->inter);
  }
  impl_->channel.reset();  // flushes the last Done (bounded linger)
  if (impl_->local != MPI_COMM_NULL) MPI_Comm_free(&impl_->local);
}

Participant Participant::bootstrap(const TransportOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (impl->options.name.empty()) throw UserError("a participant needs a name (--fsi-name=NAME)");
  const WorldLayout layout = discover_world(false);
  impl->local = layout.local;
  MPI_Comm_rank(impl->local, &impl->rank);
  MPI_Comm_size(impl->local, &impl->size);
  std::string endpoint = options.endpoint;
  std::string token = options.run_token;
  if (layout.mpmd) {
    if (options.launch == LaunchMode::Separate || options.launch == LaunchMode::Standalone)
      throw UserError(impl->who() + " was asked for launch mode '" + to_string(options.launch) +
                      "' but was started in an MPMD mpirun with other programs");
    impl->mode = LaunchMode::Mpmd;
    std::string shared_endpoint, shared_token;
    mpmd_share_endpoint(layout, shared_endpoint, shared_token);
    if (endpoint.empty()) endpoint = shared_endpoint;
    if (token.empty()) token = shared_token;
    impl->inter = mpmd_intercomm_to_coupler(layout);
  } else if (options.launch == LaunchMode::Standalone ||
             (options.launch == LaunchMode::Auto && endpoint.empty())) {
    impl->mode = LaunchMode::Standalone;
    return Participant(std::move(impl));
  } else if (options.launch == LaunchMode::Mpmd) {
    throw UserError(impl->who() +
                    " was asked for an MPMD launch but MPI_COMM_WORLD holds only "
                    "this program: mpirun -np 1 fsi-coupler S : -np N " +
                    options.name + " S");
  } else {
    impl->mode = LaunchMode::Separate;
    if (endpoint.empty())
      throw UserError(impl->who() +
                      ": separate launch needs the coupler's control endpoint "
                      "(--fsi-endpoint=URI or FSI_ENDPOINT)");
  }

  // Hello -> Welcome (rank 0), broadcast to the group.
  GroupMessage& m = impl->message;
  if (impl->rank == 0) {
    ChannelOptions copt;
    copt.heartbeat_interval_s = options.heartbeat_interval_s;
    copt.peer_timeout_s = options.peer_timeout_s;
    copt.run_token = token;
    copt.self_name = options.name;
    impl->channel.emplace(ControlChannel::connect(endpoint, copt));
    v1::Envelope hello;
    auto* h = hello.mutable_hello();
    h->set_name(options.name);
    h->set_role(options.role);
    h->set_ranks(static_cast<std::uint32_t>(impl->size));
    h->set_protocol_version(kProtocolVersion);
    for (const auto& c : options.capabilities) h->add_capabilities(c);
    h->set_appnum(layout.mpmd ? layout.appnum : -1);
    impl->channel->send(kCoupler, std::move(hello));
    const auto timeout =
        std::chrono::milliseconds(static_cast<long long>(options.registration_timeout_s * 1000.0));
    auto r = impl->channel->receive("", timeout, "Welcome");
    m.failed = true;
    if (!r) {
      m.bytes = impl->who() + " got no Welcome from the coupler at " + endpoint + " within " +
                std::to_string(options.registration_timeout_s) +
                " s (is the coupler running, with the same endpoint?)";
    } else if (!r->problem.empty()) {
      m.bytes = impl->who() + ": invalid answer to Hello: " + r->problem;
    } else if (r->envelope.has_error()) {
      m.bytes = impl->who() + ": the coupler refused Hello: " + r->envelope.error().message();
    } else if (!r->envelope.has_welcome()) {
      m.bytes = impl->who() + ": expected Welcome, got " + messages::body_name(r->envelope);
    } else {
      m.failed = false;
      r->envelope.SerializeToString(&m.bytes);
      impl->channel->watch(kCoupler);
    }
  }
  broadcast(m, impl->local, impl->rank);
  if (m.failed) {
    if (m.bytes.find("refused") != std::string::npos) throw UserError(m.bytes);
    throw PeerFailure(m.bytes);
  }
  v1::Envelope welcome;
  welcome.ParseFromString(m.bytes);
  const auto& w = welcome.welcome();
  impl->coupling = messages::from_proto(w.coupling());
  impl->index = static_cast<int>(w.participant_index());
  if (impl->mode == LaunchMode::Separate) {
    if (w.data_plane().mode() != v1::DataPlane::MODE_PORT)
      throw UserError(impl->who() + " was started separately but the coupler runs in MPMD mode");
    std::optional<ControlChannel::Guard> guard;
    if (impl->rank == 0)
      guard.emplace(*impl->channel, kCoupler, "the coupler", "connecting to its MPI port");
    impl->inter = connect_port(w.data_plane().port_name(), impl->local);
  }
  return Participant(std::move(impl));
}

bool Participant::coupled() const { return impl_->mode != LaunchMode::Standalone; }
LaunchMode Participant::launch_mode() const { return impl_->mode; }
MPI_Comm Participant::comm() const { return impl_->local; }
int Participant::rank() const { return impl_->rank; }
int Participant::size() const { return impl_->size; }
const CouplingInfo& Participant::coupling() const { return impl_->coupling; }
int Participant::participant_index() const { return impl_->index; }

Command Participant::next_command() {
  Impl& p = *impl_;
  if (!coupled()) throw UserError(p.who() + " runs standalone: there is no coupler to ask");
  if (p.command_pending)
    throw UserError(p.who() + ": next_command() called before done() answered the last one");
  if (p.rank == 0) {
    const std::string failure = p.receive_command();
    if (!failure.empty()) {
      p.message.failed = true;
      p.message.bytes = failure;
    }
  }
  broadcast(p.message, p.local, p.rank);
  if (p.message.failed) throw PeerFailure(p.who() + ": " + p.message.bytes);
  p.current.ParseFromString(p.message.bytes);
  p.command_pending = true;
  Command c;
  const auto& e = p.current;
  if (e.has_advance()) {
    c.kind = CommandKind::Advance;
    c.advance = messages::from_proto(e.advance());
    p.advance_pending = true;
    p.incoming_consumed = false;
  } else if (e.has_checkpoint()) {
    c.kind = CommandKind::Checkpoint;
    c.checkpoint_window = e.checkpoint().window();
    c.directory = e.checkpoint().directory();
  } else if (e.has_restore()) {
    c.kind = CommandKind::Restore;
    c.directory = e.restore().directory();
  } else {
    c.kind = CommandKind::Stop;
    c.reason = e.stop().reason();
  }
  return c;
}

void Participant::receive(InterfaceData& out) { impl_->receive_replicated(out); }

std::size_t Participant::receive_owned(std::span<const std::int64_t> owned_ids, InterfaceData& out,
                                       MissingIds missing) {
  Impl& p = *impl_;
  p.receive_replicated(p.incoming_all);
  p.selection.update(p.incoming_all.ids(), owned_ids);
  return select_by_id(p.incoming_all, p.selection, owned_ids, out, missing);
}

std::span<const std::ptrdiff_t> Participant::received_positions() const {
  return impl_->selection.positions();
}

void Participant::done(const DoneReport& report, const InterfaceData& local_part) {
  Impl& p = *impl_;
  if (!p.command_pending) throw UserError(p.who() + ": done() called without a pending command");
  if (p.advance_pending && !p.incoming_consumed) p.receive_replicated(p.incoming_all);
  v1::Envelope reply;
  auto* d = reply.mutable_done();
  messages::to_proto(report, *d);
  if (!p.advance_pending) {
    if (p.current.has_checkpoint()) d->set_window(p.current.checkpoint().window());
    p.command_pending = false;
    if (p.current.has_stop()) p.stopped = true;
    p.send_done(reply);
    return;
  }
  const auto& adv = p.current.advance();
  d->set_window(adv.window());
  d->set_iteration(adv.iteration());
  const auto expected = messages::from_proto(adv.send_fields());
  // Every rank learns every rank's count and whether its fields match, so all fail together.
  const long long mine[2] = {static_cast<long long>(local_part.size()),
                             local_part.fields() == expected ? 1 : 0};
  p.counts_flags.resize(2 * static_cast<std::size_t>(p.size));
  MPI_Allgather(mine, 2, MPI_LONG_LONG, p.counts_flags.data(), 2, MPI_LONG_LONG, p.local);
  p.counts.resize(static_cast<std::size_t>(p.size));
  for (int r = 0; r < p.size; ++r) {
    if (!p.counts_flags[2 * r + 1]) {
      std::string want;
      for (const auto& f : expected)
        want += " " + f.name + "(" + std::to_string(f.components) + ")";
      throw UserError(p.who() + " rank " + std::to_string(r) +
                      ": done() got fields that differ from what the coupler asked for:" +
                      (want.empty() ? " none" : want));
    }
    p.counts[static_cast<std::size_t>(r)] = static_cast<std::size_t>(p.counts_flags[2 * r]);
  }
  p.advance_pending = false;
  p.command_pending = false;
  const InterfaceData* outgoing = &local_part;
  if (p.size > 1) {
    const ConcatLayout layout = concat_layout(p.counts, expected);
    if (p.rank == 0) {
      if (p.outgoing_all.fields() != expected) p.outgoing_all.set_fields(expected);
      p.outgoing_all.resize(layout.total_points);
      p.outgoing_all.time = local_part.time;
    }
    p.mpi_counts.resize(static_cast<std::size_t>(p.size));
    p.mpi_displs.resize(static_cast<std::size_t>(p.size));
    auto gather = [&](const void* send, int n, MPI_Datatype type, void* recv, int per_point) {
      for (int r = 0; r < p.size; ++r) {
        p.mpi_counts[r] = data_plane::mpi_count(p.counts[r] * per_point);
        p.mpi_displs[r] = data_plane::mpi_count(layout.point_offset[r] * per_point);
      }
      // One gather at a time: counts and displacements are reused between the calls.
      MPI_Request request = MPI_REQUEST_NULL;
      MPI_Igatherv(send, n, type, recv, p.mpi_counts.data(), p.mpi_displs.data(), type, 0, p.local,
                   &request);
      data_plane::wait_sleeping(std::span<MPI_Request>(&request, 1));
    };
    gather(local_part.ids().data(), data_plane::mpi_count(local_part.size()), MPI_INT64_T,
           p.outgoing_all.ids().data(), 1);
    for (std::size_t f = 0; f < expected.size(); ++f) {
      const int c = expected[f].components;
      gather(local_part.field(f).data(), data_plane::mpi_count(local_part.field(f).size()),
             MPI_DOUBLE,
             p.outgoing_all.values().data() + (p.rank == 0 ? layout.field_offset[f] : 0), c);
    }
    outgoing = &p.outgoing_all;
  }
  if (p.rank != 0) return;
  messages::to_proto(*outgoing, *d->mutable_outgoing());
  if (!adv.always_send() && p.sent.same(*outgoing)) {
    d->mutable_outgoing()->set_unchanged(true);
    p.send_done(reply);
    return;
  }
  p.sent.remember(*outgoing);
  p.send_done(reply);
  ControlChannel::Guard guard(*p.channel, kCoupler, "the coupler",
                              "sending interface data over MPI");
  MPI_Request requests[2];
  data_plane::isend(*outgoing, p.inter, 0, data_plane::kTagToCouplerIds,
                    data_plane::kTagToCouplerValues, requests);
  data_plane::wait_sleeping(requests);
}

void Participant::done(const DoneReport& report) {
  Impl& p = *impl_;
  if (p.advance_pending) {
    const auto expected = messages::from_proto(p.current.advance().send_fields());
    InterfaceData none(expected, 0);
    done(report, none);
    return;
  }
  done(report, InterfaceData());
}

void Participant::error(const std::string& message, ErrorKind kind) {
  Impl& p = *impl_;
  if (p.advance_pending && !p.incoming_consumed) p.receive_replicated(p.incoming_all);
  p.advance_pending = false;
  p.command_pending = false;
  if (p.rank != 0 || !p.channel) return;
  v1::Envelope reply;
  reply.mutable_error()->set_message(message);
  reply.mutable_error()->set_kind(messages::to_proto(kind));
  p.channel->send(kCoupler, std::move(reply));
}

}  // namespace fsi
