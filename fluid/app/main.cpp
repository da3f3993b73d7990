// fsi-fluid: incompressible DNS participant; runs a fluid-only scene on its own.
//   fsi-fluid SCENE --out DIR [--set key=value]... [--check [--resolved FILE]] [--restart DIR]
#include <mpi.h>

#include <iostream>

#include "fluid/coupled_run.hpp"
#include "fluid/driver.hpp"
#include "fluid/run_config.hpp"
#include "fsi/config.hpp"
#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/program_args.hpp"

namespace {

// Top-level sections that belong to other programs of a coupled scene.
const std::vector<std::string> kOtherSections = {"coupling", "schedule", "solid", "ibm", "medium",
                                                 "bench", "coupler", "transport"};

int fluid_main(const fsi::ProgramArgs& args) {
  if (fsi::fluid::coupled_scene(args)) return fsi::fluid::coupled_main(args);  // scene with [coupling]
  auto scene = fsi::config::Scene::load(args.scene, args.overrides);
  scene.validate(fsi::fluid::fluid_program_schema(), kOtherSections);
  const fsi::fluid::RunConfig config = fsi::fluid::read_run_config(scene);
  if (args.check) {
    if (!args.resolved_file.empty()) fsi::write_file_atomic(args.resolved_file, scene.to_toml());
    return 0;
  }
  MPI_Init(nullptr, nullptr);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int code = 0;
  try {
    if (rank == 0) std::filesystem::create_directories(args.out_dir);
    fsi::fluid::FluidDriver driver(config, MPI_COMM_WORLD, args.out_dir);
    driver.set_progress(true);
    const double t0 = MPI_Wtime();
    const auto steps = driver.run(args.restart_dir);
    const double wall = MPI_Wtime() - t0;
    if (rank == 0) {
      const double cells = double(driver.grid().cells_global());
      std::cout << "fsi-fluid: " << steps << " steps to t = " << driver.state().time << " s in "
                << wall << " s wall, " << 1e9 * driver.step_seconds() / (cells * double(std::max<std::int64_t>(steps, 1)))
                << " ns per cell-step; max|div u| = " << driver.diagnostics().max_divergence
                << " 1/s" << std::endl;
      if (driver.steady())
        std::cout << "fsi-fluid: steady at step " << driver.state().step << ": max|du/dt| = "
                  << driver.diagnostics().max_du_dt << " m/s^2 < fluid.steady_tolerance = "
                  << config.steady_tolerance << std::endl;
      std::cout << "fsi-fluid: " << driver.time_breakdown() << std::endl;
      fsi::write_file_atomic(std::filesystem::path(args.out_dir) / "resolved.toml", scene.to_toml());
    }
  } catch (...) {
    // Every rank sees the same user error / blow-up (collective checks), so all unwind alike.
    MPI_Finalize();
    throw;
  }
  MPI_Finalize();
  return code;
}

}  // namespace

int main(int argc, char** argv) { return fsi::run_program(argc, argv, fluid_main); }
