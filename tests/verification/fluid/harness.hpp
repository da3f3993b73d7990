#pragma once
// Shared pieces of the fluid verification cases: load a scene with overrides, run it in-process,
// norms against analytic fields, metrics.json.
#include <mpi.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fluid/driver.hpp"
#include "fsi/output.hpp"

namespace fsi::fluid::verify {

struct Context {
  std::filesystem::path config_dir;  // configs/verification
  std::filesystem::path out_dir;     // where metrics.json goes
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0;
  bool slow = false;                 // include the large grids
};

// "[a, b, c]" with full precision, for --set style overrides.
std::string real_list(const std::vector<double>& v);

RunConfig load_config(const Context& ctx, const std::string& scene,
                      const std::vector<std::string>& overrides);
std::unique_ptr<FluidDriver> run_scene(const Context& ctx, const RunConfig& config);

// sqrt(mean over interior points of (f − exact(x,y,z))²) for component c (0..2) or p (3),
// evaluated at the component's staggered positions (collective).
double l2_error(const FluidDriver& d, int c,
                const std::function<double(double, double, double)>& exact);
double max_error(const FluidDriver& d, int c,
                 const std::function<double(double, double, double)>& exact);

// Writes metrics.json in ctx.out_dir (rank 0), prints the checks, returns 0 if all passed.
int finish(const Context& ctx, const Metrics& metrics, double wall_seconds);

using Case = std::function<int(const Context&)>;

int tgv(const Context& ctx);
int poiseuille(const Context& ctx);
int startup(const Context& ctx);
int developing(const Context& ctx);
int divergence_free(const Context& ctx);
int decomposition(const Context& ctx);
int implicit_diffusion(const Context& ctx);
int sweep(const Context& ctx);
int cavity(const Context& ctx);
int abc_flow(const Context& ctx);

}  // namespace fsi::fluid::verify
