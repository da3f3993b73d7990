// Envelope validation (version, token, body, sequence), endpoint policy, and the message
// conversions between fsi/commands.hpp and fsi.v1.
#include <gtest/gtest.h>

#include "../../../common/src/messages.hpp"
#include "fsi/control_channel.hpp"
#include "fsi/error.hpp"

namespace {

fsi::v1::Envelope hello(std::uint32_t version, const std::string& token, std::uint64_t seq) {
  fsi::v1::Envelope e;
  e.set_protocol_version(version);
  e.set_run_token(token);
  e.set_seq(seq);
  e.mutable_hello()->set_name("fluid");
  return e;
}

TEST(Envelope, ValidOneHasNoProblem) {
  EXPECT_EQ(fsi::envelope_problem(hello(fsi::kProtocolVersion, "t", 1), "t", 0), "");
}

TEST(Envelope, WrongVersionTokenBodyOrSequenceAreNamed) {
  EXPECT_NE(fsi::envelope_problem(hello(2, "t", 1), "t", 0).find("protocol version 2"),
            std::string::npos);
  EXPECT_NE(fsi::envelope_problem(hello(fsi::kProtocolVersion, "x", 1), "t", 0).find("run token"),
            std::string::npos);
  auto empty = hello(fsi::kProtocolVersion, "t", 1);
  empty.clear_body();
  EXPECT_NE(fsi::envelope_problem(empty, "t", 0).find("without a body"), std::string::npos);
  EXPECT_NE(fsi::envelope_problem(hello(fsi::kProtocolVersion, "t", 3), "t", 3).find("sequence"),
            std::string::npos);
  // Error replies to rejected peers carry no token.
  auto error = hello(fsi::kProtocolVersion, "", 1);
  error.mutable_error()->set_message("refused");
  EXPECT_EQ(fsi::envelope_problem(error, "t", 0, false), "");
}

TEST(Envelope, GarbageDoesNotParseOrFailsValidation) {
  const std::string garbage("\xff\xfe garbage \x01\x02\x03 not a protobuf", 30);
  fsi::v1::Envelope e;
  const bool parsed = e.ParseFromString(garbage);
  EXPECT_TRUE(!parsed || !fsi::envelope_problem(e, "t", 0).empty());
}

TEST(Endpoint, OnlyLocalEndpointsAreAccepted) {
  EXPECT_NO_THROW(fsi::require_local_endpoint("ipc:///tmp/run/control.sock"));
  EXPECT_NO_THROW(fsi::require_local_endpoint("tcp://127.0.0.1:5555"));
  EXPECT_NO_THROW(fsi::require_local_endpoint("tcp://localhost:*"));
  EXPECT_THROW(fsi::require_local_endpoint("tcp://0.0.0.0:5555"), fsi::UserError);
  EXPECT_THROW(fsi::require_local_endpoint("tcp://*:5555"), fsi::UserError);
  EXPECT_THROW(fsi::require_local_endpoint("tcp://192.168.1.2:5555"), fsi::UserError);
  EXPECT_EQ(fsi::default_endpoint("/tmp/run"), "ipc:///tmp/run/control.sock");
  // Paths too long for a Unix socket map to one abstract socket name, the same every time.
  const std::string long_ep = fsi::default_endpoint("/tmp/" + std::string(120, 'x'));
  EXPECT_EQ(fsi::socket_address(long_ep).rfind("ipc://@fsi-", 0), 0u);
  EXPECT_EQ(fsi::socket_address(long_ep), fsi::socket_address(long_ep));
  EXPECT_NE(fsi::socket_address(long_ep), fsi::socket_address(long_ep + "2"));
  EXPECT_EQ(fsi::socket_address("ipc:///tmp/run/control.sock"), "ipc:///tmp/run/control.sock");
}

TEST(Messages, AdvanceAndDoneRoundTrip) {
  fsi::AdvanceCommand a;
  a.window = 7;
  a.t0 = 0.5;
  a.t1 = 0.75;
  a.max_dt = 1e-3;
  a.iteration = 2;
  a.implicit = true;
  a.send_fields = {{"traction", 3}};
  fsi::v1::Advance wire;
  fsi::messages::to_proto(a, wire);
  const auto back = fsi::messages::from_proto(wire);
  EXPECT_EQ(back.window, 7u);
  EXPECT_EQ(back.t1, 0.75);
  EXPECT_EQ(back.send_fields, a.send_fields);
  EXPECT_TRUE(back.must_restore());
  EXPECT_FALSE(back.must_save());

  fsi::DoneReport d;
  d.substeps = 200;
  d.suggested_dt = 3.4e-4;
  d.metrics["energy"] = 1.25;
  fsi::v1::Done done;
  fsi::messages::to_proto(d, done);
  const auto dback = fsi::messages::from_proto(done);
  EXPECT_EQ(dback.substeps, 200u);
  EXPECT_EQ(dback.metrics.at("energy"), 1.25);
}

TEST(Messages, InconsistentHeadersAreRejected) {
  fsi::v1::ExchangeHeader h;
  auto* f = h.add_fields();
  f->set_name("x");
  f->set_components(0);
  EXPECT_THROW(fsi::messages::check_header(h, "peer"), fsi::PeerFailure);
  f->set_components(3);
  EXPECT_NO_THROW(fsi::messages::check_header(h, "peer"));
  h.add_fields()->CopyFrom(*f);
  EXPECT_THROW(fsi::messages::check_header(h, "peer"), fsi::PeerFailure);
}

}  // namespace
