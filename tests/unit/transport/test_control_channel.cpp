// The ZeroMQ control channel in one process: a ROUTER and a DEALER on an ipc endpoint.
// Messages arrive validated, heartbeats keep a peer alive, silence makes receive() throw
// PeerFailure after peer_timeout_s, a closed connection is noticed at once, and malformed
// bytes are reported as problems instead of being delivered as commands.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <zmq.hpp>

#include "fsi/commands.hpp"
#include "fsi/control_channel.hpp"
#include "fsi/error.hpp"

namespace {
using namespace std::chrono_literals;

std::string endpoint(const std::string& tag) {
  return "ipc:///tmp/fsi-unit-" + tag + "-" + std::to_string(::getpid()) + ".sock";
}

fsi::ChannelOptions options(double timeout_s) {
  fsi::ChannelOptions o;
  o.heartbeat_interval_s = 0.1;
  o.peer_timeout_s = timeout_s;
  o.run_token = "token";
  return o;
}

fsi::v1::Envelope stop(const std::string& reason) {
  fsi::v1::Envelope e;
  e.mutable_stop()->set_reason(reason);
  return e;
}

TEST(ControlChannel, RoundTripWithSequenceAndToken) {
  auto coupler = fsi::ControlChannel::bind(endpoint("rt"), options(2.0));
  auto participant = fsi::ControlChannel::connect(endpoint("rt"), options(2.0));
  fsi::v1::Envelope h;
  h.mutable_hello()->set_name("solid");
  participant.send(fsi::kCoupler, h);
  auto r = coupler.receive("", 2000ms);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->problem, "");
  EXPECT_EQ(r->envelope.hello().name(), "solid");
  EXPECT_EQ(r->envelope.run_token(), "token");
  EXPECT_GE(r->envelope.seq(), 1u);
  coupler.watch(r->peer);
  coupler.send(r->peer, stop("done"));
  auto back = participant.receive(fsi::kCoupler, 2000ms);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->problem, "");
  EXPECT_EQ(back->envelope.stop().reason(), "done");
  // Heartbeats (every 0.1 s) keep both sides alive without being delivered.
  std::this_thread::sleep_for(1500ms);  // without heartbeats: silence >= 1.5 s
  EXPECT_LT(coupler.silence_s(r->peer), 1.0);
  EXPECT_FALSE(participant.receive(fsi::kCoupler, 100ms));
}

TEST(ControlChannel, LongIpcPathsStillConnect) {
  const std::string ep = "ipc:///tmp/" + std::string(150, 'd') + std::to_string(::getpid());
  auto coupler = fsi::ControlChannel::bind(ep, options(2.0));
  EXPECT_EQ(coupler.endpoint(), ep);
  auto participant = fsi::ControlChannel::connect(ep, options(2.0));
  fsi::v1::Envelope h;
  h.mutable_hello()->set_name("solid");
  participant.send(fsi::kCoupler, h);
  auto r = coupler.receive("", 2000ms);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->envelope.hello().name(), "solid");
}

TEST(ControlChannel, SilentPeerIsDeclaredDeadAfterTheTimeout) {
  // A raw DEALER says Hello and then stays connected but silent (a hung process): no
  // heartbeats, so after peer_timeout_s the coupler's wait throws.
  auto coupler = fsi::ControlChannel::bind(endpoint("silent"), options(0.6));
  zmq::context_t context(1);
  zmq::socket_t raw(context, zmq::socket_type::dealer);
  raw.set(zmq::sockopt::linger, 0);
  raw.connect(endpoint("silent"));
  fsi::v1::Envelope e;
  e.set_protocol_version(fsi::kProtocolVersion);
  e.set_run_token("token");
  e.set_seq(1);
  e.mutable_hello()->set_name("fluid");
  raw.send(zmq::buffer(e.SerializeAsString()));
  auto r = coupler.receive("", 2000ms);
  ASSERT_TRUE(r);
  coupler.watch(r->peer);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    coupler.receive_from(r->peer, "participant 'fluid'", "Done");
    FAIL() << "expected PeerFailure";
  } catch (const fsi::PeerFailure& f) {
    EXPECT_NE(std::string(f.what()).find("no message for"), std::string::npos) << f.what();
  }
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(waited, 0.55);
  EXPECT_LT(waited, 2.0);
}

TEST(ControlChannel, VanishedParticipantIsNoticedBeforeTheTimeout) {
  auto coupler = fsi::ControlChannel::bind(endpoint("vanish"), options(30.0));
  fsi::PeerId peer;
  {
    auto participant = fsi::ControlChannel::connect(endpoint("vanish"), options(30.0));
    fsi::v1::Envelope h;
    h.mutable_hello()->set_name("fluid");
    participant.send(fsi::kCoupler, h);
    auto r = coupler.receive("", 2000ms);
    ASSERT_TRUE(r);
    peer = r->peer;
    coupler.watch(peer);
  }  // the participant's socket closes, as when its process ends
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(coupler.receive_from(peer, "participant 'fluid'", "Done"), fsi::PeerFailure);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(waited, 5.0);  // far below the 30 s peer timeout
  EXPECT_NE(coupler.gone(peer), "");
}

TEST(ControlChannel, ParticipantNoticesAClosedConnectionAtOnce) {
  auto participant = fsi::ControlChannel::connect(endpoint("closed"), options(30.0));
  {
    auto coupler = fsi::ControlChannel::bind(endpoint("closed"), options(30.0));
    fsi::v1::Envelope h;
    h.mutable_hello()->set_name("fluid");
    participant.send(fsi::kCoupler, h);
    ASSERT_TRUE(coupler.receive("", 2000ms));
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    participant.receive_from(fsi::kCoupler, "the coupler", "the next command");
    FAIL() << "expected PeerFailure";
  } catch (const fsi::PeerFailure& e) {
    EXPECT_NE(std::string(e.what()).find("the coupler"), std::string::npos) << e.what();
  }
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(waited, 5.0);  // far below the 30 s peer timeout
}

TEST(ControlChannel, GarbageAndWrongTokensAreReportedAsProblems) {
  auto coupler = fsi::ControlChannel::bind(endpoint("garbage"), options(2.0));
  zmq::context_t context(1);
  zmq::socket_t raw(context, zmq::socket_type::dealer);
  raw.set(zmq::sockopt::linger, 0);
  raw.connect(endpoint("garbage"));
  raw.send(zmq::str_buffer("\xff\xfe not a protobuf"));
  auto r = coupler.receive("", 2000ms);
  ASSERT_TRUE(r);
  EXPECT_NE(r->problem, "");
  fsi::v1::Envelope e;
  e.set_protocol_version(fsi::kProtocolVersion);
  e.set_run_token("other");
  e.set_seq(1);
  e.mutable_hello()->set_name("x");
  raw.send(zmq::buffer(e.SerializeAsString()));
  r = coupler.receive("", 2000ms);
  ASSERT_TRUE(r);
  EXPECT_NE(r->problem.find("run token"), std::string::npos) << r->problem;
}

}  // namespace
