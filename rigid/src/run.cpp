#include "fsi/rigid/run.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "fsi/config.hpp"
#include "fsi/output.hpp"
#include "fsi/program_args.hpp"
#include "fsi/rigid/coupled_rigid.hpp"
#include "fsi/rigid/rigid_body.hpp"
#include "fsi/rigid/schema.hpp"
#include "fsi/serve.hpp"

namespace fsi::rigid {

namespace {
namespace fs = std::filesystem;

void write_markers(const RigidBody& body, const fs::path& file) {
  const std::size_t n = body.marker_count();
  std::vector<double> x(3 * n), nrm(3 * n), a(n);
  body.positions(x);
  body.normals(nrm);
  body.areas(a);
  std::string text = "id,x,y,z,nx,ny,nz,area\n";
  char row[256];
  for (std::size_t k = 0; k < n; ++k) {
    std::snprintf(row, sizeof row, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", k, x[3 * k], x[3 * k + 1],
                  x[3 * k + 2], nrm[3 * k], nrm[3 * k + 1], nrm[3 * k + 2], a[k]);
    text += row;
  }
  write_file_atomic(file, text);
}

int run(const ProgramArgs& args) {
  auto scene = config::Scene::load(args.scene, args.overrides);
  scene.validate(config::common_schema(), {"*"});
  scene.validate(rigid_schema(), {"*"});
  RigidBody body(scene.table("solid"));
  if (args.check) {
    if (!args.resolved_file.empty()) write_file_atomic(args.resolved_file, scene.to_toml());
    return 0;
  }
  const std::string name = args.name.empty() ? "solid" : args.name;
  if (!scene.has("coupling")) {
    fs::create_directories(args.out_dir);
    write_markers(body, fs::path(args.out_dir) / "markers.csv");
    std::cout << "fsi-rigid: " << body.marker_count() << " surface markers written to "
              << (fs::path(args.out_dir) / "markers.csv").string() << std::endl;
    return 0;
  }
  return run_participant(args, scene, {name, "solid", {"implicit", "checkpoint", "by-id"}},
                         [&](Participant& link) {
                           if (link.rank() == 0)
                             std::cout << "fsi-rigid: coupled, " << body.marker_count() << " surface markers, motion "
                                       << scene.table("solid").string("motion") << std::endl;
                           return make_coupled_rigid(body, link.rank(), name, fs::path(args.out_dir) / name);
                         });
}
}  // namespace

int main(int argc, char** argv) { return run_program(argc, argv, run); }

}  // namespace fsi::rigid
