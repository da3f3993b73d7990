#pragma once
// Shared bits of the solid verification programs: argument parsing (SCENE OUT_DIR [--set k=v]...),
// scene loading with the [verify] section of each case, MPI set-up.
#include <mpi.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "fsi/config.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/solid/model.hpp"
#include "fsi/solid/schema.hpp"

namespace fsi::solid::verify {

struct Case {
  config::Scene scene;
  std::filesystem::path out;
  std::vector<std::string> overrides;
  std::string scene_file;
};

inline Case load_case(int argc, char** argv, const config::Section& verify_section) {
  if (argc < 3) throw UserError("usage: verify SCENE OUT_DIR [--set key=value]...");
  std::vector<std::string> overrides;
  for (int i = 3; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--set") overrides.push_back(argv[i + 1]);
  Case c{config::Scene::load(argv[1], overrides), argv[2], overrides, argv[1]};
  config::Schema schema = solid_schema();
  schema.push_back(verify_section);
  c.scene.validate(schema, {"*"});
  std::filesystem::create_directories(c.out);
  return c;
}

inline int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

// Runs body() under MPI, writes nothing itself; returns 0 when the metrics passed.
template <class F>
int run(int argc, char** argv, F&& body) {
  MPI_Init(&argc, &argv);
  int rc = 0;
  try {
    rc = body() ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << argv[0] << ": " << e.what() << "\n";
    rc = 2;
  }
  MPI_Finalize();
  return rc;
}

inline void report(const Metrics& m, const std::filesystem::path& out, double wall, int rank) {
  if (rank != 0) return;
  m.write(out / "metrics.json", wall);
  for (const auto& c : m.checks())
    std::cout << (c.passed() ? "PASS " : "FAIL ") << c.name << ": " << c.value << " (reference " << c.reference
              << ", tolerance " << c.tolerance << ")\n";
}

}  // namespace fsi::solid::verify
