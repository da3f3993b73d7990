// A misbehaving peer for the transport tests: connects to the coupler's control endpoint
// without MPI and sends one bad first message, then expects an Error reply within 5 s.
//   bad_peer ENDPOINT version|token|garbage|name [TOKEN]
// Exits 0 if the coupler answered with Error (printing its text), 1 otherwise.
#include <cstdio>
#include <string>
#include <zmq.hpp>

#include "fsi/commands.hpp"
#include "fsi/v1/control.pb.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bad_peer ENDPOINT version|token|garbage|name [TOKEN]\n");
    return 2;
  }
  const std::string endpoint = argv[1];
  const std::string what = argv[2];
  const std::string token = argc > 3 ? argv[3] : "";
  zmq::context_t context(1);
  zmq::socket_t socket(context, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::linger, 0);
  socket.connect(endpoint);
  fsi::v1::Envelope e;
  e.set_protocol_version(fsi::kProtocolVersion);
  e.set_run_token(token);
  e.set_seq(1);
  auto* h = e.mutable_hello();
  h->set_name("a");
  h->set_ranks(1);
  h->set_protocol_version(fsi::kProtocolVersion);
  h->set_appnum(-1);
  std::string bytes;
  if (what == "version") {
    e.set_protocol_version(7);
    h->set_protocol_version(7);
  } else if (what == "token") {
    e.set_run_token("not-" + token);
  } else if (what == "name") {
    h->set_name("intruder");
  }
  if (what == "garbage")
    bytes = std::string("\xff\xfe garbage \x01\x02\x03 not a protobuf", 30);
  else
    bytes = e.SerializeAsString();
  socket.send(zmq::buffer(bytes));
  zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
  zmq::poll(&item, 1, std::chrono::milliseconds(5000));
  if (!(item.revents & ZMQ_POLLIN)) {
    std::printf("bad_peer %s: no answer within 5 s\n", what.c_str());
    return 1;
  }
  zmq::message_t reply;
  if (!socket.recv(reply)) return 1;
  fsi::v1::Envelope answer;
  if (!answer.ParseFromArray(reply.data(), static_cast<int>(reply.size())) || !answer.has_error()) {
    std::printf("bad_peer %s: answer is not an Error\n", what.c_str());
    return 1;
  }
  if (!answer.run_token().empty()) {
    std::printf("bad_peer %s: the Error revealed the run token\n", what.c_str());
    return 1;
  }
  std::printf("bad_peer %s: rejected: %s\n", what.c_str(), answer.error().message().c_str());
  return 0;
}
