// Bounded fuzzing of the two decoders that read what others wrote (issue 9):
//   fsi_fuzz envelope COUNT SEED          the control plane's decoding of a ZeroMQ frame: protobuf
//                                         Envelope parse, envelope_problem (version, token, body,
//                                         sequence), then the body's checks and conversions
//                                         (exchange headers, Advance/Done/CouplingSummary)
//   fsi_fuzz scene COUNT SEED FILE...     the scene loader: TOML parse, validation against the
//                                         common and fluid schemas, fsi-fluid's typed read
// Inputs: random bytes, and mutations of valid seeds (encoded envelopes of every body kind; the
// shipped scenes): bit flips, byte insertions and deletions, truncation, splices of two inputs;
// for scenes also line deletion/duplication, values replaced by hostile ones (huge or negative
// numbers, nan, inf, wrong types, deep arrays) and keys renamed. Property: no crash (the
// process, also under ASan/UBSan), and every input is either accepted or rejected with a
// non-empty message of the documented kind (an envelope problem string / PeerFailure; a
// UserError for scenes); anything else — another exception type, an empty message — fails.
// An accepted envelope must re-encode to bytes that decode to the same message.
#include <google/protobuf/stubs/logging.h>

#include <chrono>
#include <ctime>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../../../common/src/messages.hpp"
#include "fluid/run_config.hpp"
#include "fsi/config.hpp"
#include "fsi/control_channel.hpp"
#include "fsi/error.hpp"

namespace {

using Bytes = std::string;
using Rng = std::mt19937_64;

struct Tally {
  long accepted = 0, rejected = 0, failures = 0;
  std::string first_failure;
  void fail(const std::string& why, const Bytes& input) {
    if (failures++ == 0) {
      first_failure = why;
      std::ofstream("fuzz_failure.bin", std::ios::binary) << input;  // for reproduction
    }
  }
};

std::size_t pick(Rng& rng, std::size_t n) { return n == 0 ? 0 : std::size_t(rng() % n); }

Bytes random_bytes(Rng& rng, std::size_t max_len) {
  Bytes b(pick(rng, max_len + 1), '\0');
  for (auto& c : b) c = char(rng());
  return b;
}

// Generic byte-level mutations.
Bytes mutate_bytes(Rng& rng, Bytes b, const std::vector<Bytes>& pool) {
  const int n = 1 + int(pick(rng, 8));
  for (int m = 0; m < n; ++m) {
    switch (pick(rng, 7)) {
      case 0:
        if (!b.empty()) b[pick(rng, b.size())] ^= char(1u << pick(rng, 8));
        break;
      case 1:
        if (!b.empty()) b[pick(rng, b.size())] = char(rng());
        break;
      case 2: b.insert(pick(rng, b.size() + 1), 1, char(rng())); break;
      case 3:
        if (!b.empty()) b.erase(pick(rng, b.size()), 1 + pick(rng, 8));
        break;
      case 4: b.resize(pick(rng, b.size() + 1)); break;
      case 5: {  // splice a piece of another input
        const Bytes& o = pool[pick(rng, pool.size())];
        const std::size_t at = pick(rng, o.size() + 1), len = pick(rng, o.size() - at + 1);
        b.insert(pick(rng, b.size() + 1), o.substr(at, len));
        break;
      }
      default:  // interesting bytes: varint continuation, lengths, 0, 0xff
        if (!b.empty()) b[pick(rng, b.size())] = "\x80\xff\x00\x7f\x0a\x12\x08"[pick(rng, 7)];
    }
  }
  return b;
}

// --- envelopes -------------------------------------------------------------------------------
const std::string kToken = "fuzz-token";

std::vector<Bytes> envelope_seeds() {
  std::vector<fsi::v1::Envelope> es(9);
  for (std::size_t i = 0; i < es.size(); ++i) {
    es[i].set_protocol_version(fsi::kProtocolVersion);
    es[i].set_run_token(kToken);
    es[i].set_seq(i + 1);
  }
  auto* h = es[0].mutable_hello();
  h->set_name("fluid");
  h->set_role("fluid");
  h->set_ranks(2);
  h->set_protocol_version(fsi::kProtocolVersion);
  h->add_capabilities("implicit");
  auto* w = es[1].mutable_welcome();
  w->set_run_token(kToken);
  w->mutable_coupling()->set_scheme("serial-implicit");
  w->mutable_coupling()->set_window(0.01);
  (*w->mutable_coupling()->mutable_settings())["acceleration"] = "iqn-ils";
  w->mutable_data_plane()->set_mode(fsi::v1::DataPlane::MODE_PORT);
  w->mutable_data_plane()->set_port_name("port:0");
  auto* a = es[2].mutable_advance();
  a->set_window(3);
  a->set_t0(0.1);
  a->set_t1(0.2);
  auto* f = a->mutable_incoming()->add_fields();
  f->set_name("traction");
  f->set_components(3);
  a->mutable_incoming()->set_point_count(100);
  a->add_send_fields()->set_name("position");
  (*a->mutable_settings())["breaking"] = "true";
  es[3].mutable_checkpoint()->set_directory("/tmp/x");
  es[4].mutable_restore()->set_directory("/tmp/x");
  es[5].mutable_stop()->set_reason("end");
  auto* d = es[6].mutable_done();
  d->set_window(3);
  d->set_substeps(7);
  auto* g = d->mutable_outgoing()->add_fields();
  g->set_name("velocity");
  g->set_components(3);
  (*d->mutable_metrics())["energy"] = 1.5;
  es[7].mutable_error()->set_message("boom");
  es[7].mutable_error()->set_kind(fsi::v1::Error::KIND_BLOW_UP);
  es[8].mutable_heartbeat();
  std::vector<Bytes> out;
  for (const auto& e : es) out.push_back(e.SerializeAsString());
  return out;
}

// The receiving side's decode of one frame (ControlChannel's deliver, then what the coupler and
// participants do with a body). Returns "" if accepted, else the rejection message; throws
// only for what is not a documented rejection.
std::string decode_envelope(const Bytes& frame) {
  fsi::v1::Envelope e;
  if (!e.ParseFromArray(frame.data(), int(frame.size())))
    return "not a protobuf Envelope (" + std::to_string(frame.size()) + " bytes)";
  const std::string problem = fsi::envelope_problem(e, kToken, 0, !e.has_error());
  if (!problem.empty()) return problem;
  try {
    if (e.has_advance()) {
      fsi::messages::check_header(e.advance().incoming(), "peer");
      (void)fsi::messages::from_proto(e.advance());
    } else if (e.has_done()) {
      fsi::messages::check_header(e.done().outgoing(), "peer");
      (void)fsi::messages::from_proto(e.done());
    } else if (e.has_welcome()) {
      (void)fsi::messages::from_proto(e.welcome().coupling());
    } else if (e.has_error()) {
      (void)fsi::messages::from_proto(e.error().kind());
    }
  } catch (const fsi::PeerFailure& x) {
    if (std::string(x.what()).empty()) throw std::logic_error("PeerFailure without a message");
    return x.what();
  }
  if (std::string(fsi::messages::body_name(e)).empty()) return "unnamed body";
  // Round trip: what we accepted re-encodes to the same message.
  fsi::v1::Envelope again;
  if (!again.ParseFromString(e.SerializeAsString()) || again.SerializeAsString() != e.SerializeAsString())
    throw std::logic_error("accepted envelope does not round-trip");
  return "";
}

void fuzz_envelopes(long count, Rng& rng, Tally& t) {
  const std::vector<Bytes> seeds = envelope_seeds();
  for (const auto& s : seeds)
    if (!decode_envelope(s).empty()) t.fail("a valid seed envelope was rejected: " + decode_envelope(s), s);
  for (long n = 0; n < count; ++n) {
    const Bytes in = n % 4 == 0 ? random_bytes(rng, 256) : mutate_bytes(rng, seeds[pick(rng, seeds.size())], seeds);
    try {
      const std::string why = decode_envelope(in);
      (why.empty() ? t.accepted : t.rejected)++;
    } catch (const std::exception& x) {
      t.fail(std::string("envelope decode threw ") + typeid(x).name() + ": " + x.what(), in);
    }
  }
}

// --- scenes ----------------------------------------------------------------------------------
const std::vector<std::string> kHostileValues = {
    "0", "-1", "1e308", "-1e308", "nan", "inf", "-inf", "9223372036854775807", "-9223372036854775808",
    "4294967297", "2147483648", "\"\"", "\"x\"", "true", "[]", "[[]]", "[1, 2]", "[1.0, \"a\"]",
    "{}", "{a = 1}", "1979-05-27T07:32:00Z", "0x7fffffff", "1e-320", "[0, 0, 0]", "[1e9, 1e9, 1e9]",
    "[[[[[[[[1]]]]]]]]", "\"\\u0000\"", "'''\n'''"};

Bytes mutate_scene(Rng& rng, const Bytes& text, const std::vector<Bytes>& pool) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  if (lines.empty()) return mutate_bytes(rng, text, pool);
  const int n = 1 + int(pick(rng, 4));
  for (int m = 0; m < n; ++m) {
    std::string& l = lines[pick(rng, lines.size())];
    const auto eq = l.find('=');
    switch (pick(rng, 6)) {
      case 0: l = mutate_bytes(rng, l, pool); break;
      case 1: lines.erase(lines.begin() + long(pick(rng, lines.size()))); break;
      case 2: {
        const std::string copy = l;
        lines.insert(lines.begin() + long(pick(rng, lines.size())), copy);
        break;
      }
      case 3:
        if (eq != std::string::npos) l = l.substr(0, eq + 1) + " " + kHostileValues[pick(rng, kHostileValues.size())];
        break;
      case 4:
        if (eq != std::string::npos && eq > 0) l.insert(pick(rng, eq), 1, "abcxyz_."[pick(rng, 8)]);
        break;
      default: {  // a new (maybe unknown, maybe duplicate) table header
        std::string header = "[";
        header.push_back("abcf"[pick(rng, 4)]);
        header.push_back(']');
        lines.insert(lines.begin() + long(pick(rng, lines.size())), header);
      }
    }
    if (lines.empty()) break;
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// Returns "" if the scene is accepted by the loader, the validation and fsi-fluid's reading;
// else the UserError message.
std::string load_scene(const Bytes& text) {
  try {
    auto scene = fsi::config::Scene::parse(text, "fuzz.toml", {});
    scene.validate(fsi::config::common_schema(), {"*"});
    if (scene.has("fluid")) {
      scene.validate(fsi::fluid::fluid_program_schema(), {"*"});
      (void)fsi::fluid::read_run_config(scene);
    }
    (void)scene.to_toml();
    return "";
  } catch (const fsi::UserError& e) {
    if (std::string(e.what()).empty()) throw std::logic_error("UserError without a message");
    return e.what();
  }
}

void fuzz_scenes(long count, Rng& rng, const std::vector<Bytes>& seeds, Tally& t) {
  for (long n = 0; n < count; ++n) {
    const Bytes& seed = seeds[pick(rng, seeds.size())];
    const Bytes in = n % 10 == 0 ? random_bytes(rng, 512) : n % 3 == 0 ? mutate_bytes(rng, seed, seeds)
                                                                       : mutate_scene(rng, seed, seeds);
    try {
      const std::string why = load_scene(in);
      if (why.empty()) ++t.accepted;
      else ++t.rejected;
    } catch (const std::exception& x) {
      t.fail(std::string("scene loading threw ") + typeid(x).name() + " (not a UserError): " + x.what(), in);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: fsi_fuzz envelope|scene COUNT SEED [SCENE.toml...]\n");
    return 2;
  }
  const std::string mode = argv[1];
  // The parser logs every string field with invalid UTF-8; the rejection itself is what counts.
  google::protobuf::SetLogHandler(nullptr);
  const long count = std::stol(argv[2]);
  Rng rng(std::stoull(argv[3]));
  Tally t;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  if (mode == "envelope") {
    fuzz_envelopes(count, rng, t);
  } else if (mode == "scene") {
    std::vector<Bytes> seeds;
    for (int i = 4; i < argc; ++i) {
      std::ifstream f(argv[i], std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      seeds.push_back(ss.str());
    }
    if (seeds.empty()) {
      std::fprintf(stderr, "fsi_fuzz scene: give seed scenes\n");
      return 2;
    }
    fuzz_scenes(count, rng, seeds, t);
  } else {
    std::fprintf(stderr, "fsi_fuzz: unknown mode %s\n", mode.c_str());
    return 2;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf("fsi_fuzz %s: %ld inputs in %.1f s wall, %.1f s CPU: %ld accepted, %ld rejected with a message, "
              "%ld failures\n", mode.c_str(), count, s, cpu, t.accepted, t.rejected, t.failures);
  // The budget is 60 s of this process's CPU time (the wall clock of a loaded machine also
  // counts the other jobs; ctest's timeout is the wall-clock backstop).
  if (cpu > 60.0) {
    std::printf("over the 60 s budget\n");
    return 1;
  }
  if (t.failures) std::printf("first failure (input in fuzz_failure.bin): %s\n", t.first_failure.c_str());
  return t.failures ? 1 : 0;
}
