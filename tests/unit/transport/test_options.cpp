// Transport options from arguments: --fsi-* flags are consumed, the others stay in argv.
#include <gtest/gtest.h>

#include "fsi/bootstrap.hpp"
#include "fsi/error.hpp"

namespace {

TEST(TransportOptions, ArgumentsAreConsumedAndParsed) {
  std::string a0 = "prog", a1 = "scene.toml", a2 = "--fsi-endpoint=ipc:///tmp/x.sock",
              a3 = "--fsi-token=abc", a4 = "--fsi-launch=separate", a5 = "--fsi-peer-timeout=2.5",
              a6 = "--fsi-name=solid", a7 = "--other";
  char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), a4.data(),
                  a5.data(), a6.data(), a7.data(), nullptr};
  int argc = 8;
  fsi::TransportOptions o;
  o.apply_args(argc, argv);
  EXPECT_EQ(argc, 3);
  EXPECT_STREQ(argv[1], "scene.toml");
  EXPECT_STREQ(argv[2], "--other");
  EXPECT_EQ(argv[3], nullptr);
  EXPECT_EQ(o.endpoint, "ipc:///tmp/x.sock");
  EXPECT_EQ(o.run_token, "abc");
  EXPECT_EQ(o.launch, fsi::LaunchMode::Separate);
  EXPECT_DOUBLE_EQ(o.peer_timeout_s, 2.5);
  EXPECT_EQ(o.name, "solid");
}

TEST(TransportOptions, BadValuesAreUserErrors) {
  EXPECT_THROW(fsi::parse_launch_mode("parallel"), fsi::UserError);
  std::string a0 = "prog", a1 = "--fsi-peer-timeout=-1";
  char* argv[] = {a0.data(), a1.data(), nullptr};
  int argc = 2;
  fsi::TransportOptions o;
  EXPECT_THROW(o.apply_args(argc, argv), fsi::UserError);
  EXPECT_EQ(fsi::parse_launch_mode("mpmd"), fsi::LaunchMode::Mpmd);
  EXPECT_EQ(fsi::to_string(fsi::LaunchMode::Standalone), "standalone");
}

}  // namespace
