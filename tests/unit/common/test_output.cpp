// Atomic writes and metrics.json.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fsi/output.hpp"

TEST(Output, AtomicWriteLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "fsi_test_output";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  fsi::write_file_atomic(dir / "a.txt", "hello");
  fsi::write_file_atomic(dir / "a.txt", "world");
  std::ifstream in(dir / "a.txt");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "world");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  std::filesystem::remove_all(dir);
}

TEST(Output, MetricsPassFailAndJson) {
  fsi::Metrics m("demo");
  m.add({"order", 2.01, 2.0, 0.05, fsi::Check::Kind::AbsDiff});
  EXPECT_TRUE(m.passed());
  m.add({"error", 1e-3, 1e-4, 0.0, fsi::Check::Kind::AtMost});
  EXPECT_FALSE(m.passed());
  const std::string j = m.to_json(1.5);
  EXPECT_NE(j.find("\"passed\": false"), std::string::npos);
  EXPECT_NE(j.find("\"name\": \"order\""), std::string::npos);
  fsi::Check nan{"x", std::nan(""), 0.0, 1.0, fsi::Check::Kind::AbsDiff};
  EXPECT_FALSE(nan.passed());
}
