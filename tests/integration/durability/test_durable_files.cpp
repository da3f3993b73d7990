// Durable files (issue 9, "Nothing lost"): SHA-256 against the FIPS 180-4 / NIST test vectors,
// writers that report a full device (/dev/full) naming the file and leave no temporary, and
// checkpoint manifests that catch truncation, appended bytes and flipped bytes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "coupler/checkpoint_store.hpp"
#include "fsi/checksum.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"

namespace fs = std::filesystem;
using fsi::coupling::CheckpointStore;

namespace {
std::string sha(const std::string& s) {
  fsi::Sha256 h;
  h.update(s);
  return h.hex_digest();
}
// One folder per test and process: ctest runs the discovered cases of this file in parallel.
fs::path fresh_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = info ? std::string(info->test_suite_name()) + "_" + info->name() : "none";
  const fs::path d = fs::temp_directory_path() / ("fsi_durable_" + name + "_" + test + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void write(const fs::path& p, const std::string& text, std::ios::openmode mode = std::ios::trunc) {
  std::ofstream(p, std::ios::binary | mode) << text;
}
std::string message_of(auto&& f) {
  try {
    f();
  } catch (const fsi::UserError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Sha256, NistVectors) {
  EXPECT_EQ(sha(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // one million 'a', fed in uneven pieces (exercises the partial-block buffer)
  fsi::Sha256 h;
  const std::string piece(997, 'a');
  std::size_t done = 0;
  for (; done + piece.size() <= 1000000; done += piece.size()) h.update(piece);
  h.update(std::string(1000000 - done, 'a'));
  EXPECT_EQ(h.hex_digest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FileEqualsString) {
  const fs::path d = fresh_dir("sha_file");
  std::string big;
  for (int i = 0; i < 1200000; ++i) big += char('a' + i % 26);  // 1.2 MB: two 1 MiB read pieces
  write(d / "f", big);
  EXPECT_EQ(fsi::sha256_file(d / "f"), sha(big));
  EXPECT_NE(message_of([&] { fsi::sha256_file(d / "missing"); }).find("missing"), std::string::npos);
}

TEST(DiskFull, CsvWriterNamesTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  const std::string msg = message_of([] {
    fsi::CsvWriter w("/dev/full", {"a", "b"});
    w.row({1.0, 2.0});
  });
  EXPECT_NE(msg.find("/dev/full"), std::string::npos) << msg;
  EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
}

TEST(DiskFull, CsvRowsReadBackExactly) {
  const fs::path d = fresh_dir("csv");
  {
    fsi::CsvWriter w(d / "h.csv", {"step", "x"});
    w.row({1.0, 0.1});
    w.row({2.0, 1.0 / 3.0});
  }
  {
    fsi::CsvWriter w(d / "h.csv", {"step", "x"}, true);  // append: no second header
    w.row({3.0, -2.5e-300});
  }
  EXPECT_EQ(read(d / "h.csv"), "step,x\n1,0.1\n2,0.3333333333333333\n3,-2.5e-300\n");
  fsi::copy_csv_rows_before(d / "h.csv", d / "g.csv", 3);
  EXPECT_EQ(read(d / "g.csv"), "step,x\n1,0.1\n2,0.3333333333333333\n");
}

TEST(DiskFull, AtomicWriteFailureRemovesTheTemporary) {
  // The rename fails (the target is a non-empty directory): the error names the file and the
  // temporary written before is gone. (A full device is tested by integration_durability_disk_full.)
  const fs::path d = fresh_dir("atomic");
  fs::create_directories(d / "target" / "inside");
  const std::string msg = message_of([&] { fsi::write_file_atomic(d / "target", "new"); });
  EXPECT_NE(msg.find("target"), std::string::npos) << msg;
  EXPECT_EQ(std::distance(fs::directory_iterator(d), {}), 1);  // only "target"
  EXPECT_TRUE(fs::is_directory(d / "target" / "inside"));
}

class Manifest : public ::testing::Test {
 protected:
  // Two checkpoints (windows 4 and 9) with a participant file each.
  void SetUp() override {
    run = fresh_dir("manifest");
    CheckpointStore store(run, 3);
    for (int w : {4, 9}) {
      auto pending = store.begin(w);
      write(pending.dir() / "fluid.h5", std::string(1000, char('a' + w)));
      pending.commit("state of window " + std::to_string(w));
    }
    newest = run / "checkpoints" / "window_000000009";
  }
  fs::path run, newest;
};

TEST_F(Manifest, IntactCheckpointsVerify) {
  EXPECT_EQ(CheckpointStore::verify(newest), "");
  const auto c = CheckpointStore::newest_intact(run);
  EXPECT_EQ(c.dir, newest);
  EXPECT_TRUE(c.skipped.empty());
  EXPECT_NE(read(newest / CheckpointStore::manifest_name).find("fluid.h5"), std::string::npos);
}

TEST_F(Manifest, DamageIsNamedAndTheEarlierOneIsTaken) {
  const std::string original = read(newest / "fluid.h5");
  struct Case {
    std::string damaged, expect;
  };
  std::string flipped = original;
  flipped[500] = char(flipped[500] ^ 0x01);
  for (const Case& c : {Case{original.substr(0, 600), "(truncated)"}, Case{original + "garbage", "(data appended)"},
                        Case{flipped, "SHA-256"}}) {
    write(newest / "fluid.h5", c.damaged);
    const std::string why = CheckpointStore::verify(newest);
    EXPECT_NE(why.find("fluid.h5"), std::string::npos) << why;
    EXPECT_NE(why.find(c.expect), std::string::npos) << why;
    const auto choice = CheckpointStore::newest_intact(run);
    EXPECT_EQ(choice.dir.filename(), "window_000000004");
    ASSERT_EQ(choice.skipped.size(), 1u);
    EXPECT_NE(choice.skipped[0].find("window_000000009: fluid.h5"), std::string::npos) << choice.skipped[0];
  }
  fs::remove(newest / CheckpointStore::manifest_name);
  EXPECT_NE(CheckpointStore::verify(newest).find("manifest.sha256 is missing"), std::string::npos);
  // nothing intact: the error lists every checkpoint with its reason
  write(run / "checkpoints" / "window_000000004" / "coupler.state", "other");
  const std::string msg = message_of([&] { CheckpointStore::newest_intact(run); });
  EXPECT_NE(msg.find("window_000000004: coupler.state"), std::string::npos) << msg;
  EXPECT_NE(msg.find("window_000000009: manifest.sha256"), std::string::npos) << msg;
}

TEST_F(Manifest, FailedCheckpointLeavesNoPartialDirectory) {
  CheckpointStore store(run, 3);
  try {
    auto pending = store.begin(14);
    write(pending.dir() / "fluid.h5", "half");
    throw fsi::UserError("a participant failed");
  } catch (const fsi::UserError&) {
  }
  EXPECT_FALSE(fs::exists(run / "checkpoints" / "window_000000014.partial"));
  EXPECT_FALSE(fs::exists(run / "checkpoints" / "window_000000014"));
}
