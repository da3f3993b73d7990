#include "harness.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "fsi/config.hpp"

namespace fsi::fluid::verify {

std::string real_list(const std::vector<double>& v) {
  std::string s = "[";
  char buf[40];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", v[i]);
    s += (i ? ", " : "") + std::string(buf);
  }
  return s + "]";
}

RunConfig load_config(const Context& ctx, const std::string& scene,
                      const std::vector<std::string>& overrides) {
  auto s = fsi::config::Scene::load(ctx.config_dir / scene, overrides);
  s.validate(fluid_program_schema());
  return read_run_config(s);
}

std::unique_ptr<FluidDriver> run_scene(const Context& ctx, const RunConfig& config) {
  auto d = std::make_unique<FluidDriver>(config, ctx.comm, std::filesystem::path{});
  d->run();
  return d;
}

namespace {
template <class Reduce>
double reduce_error(const FluidDriver& d, int c, const std::function<double(double, double, double)>& exact,
                    Reduce&& acc, MPI_Op op, bool mean) {
  const Grid& g = d.grid();
  const Field& f = c < 3 ? d.state().vel[c] : d.state().p;
  double s = 0.0;
  for (int k = 1; k <= g.n_local[2]; ++k)
    for (int j = 1; j <= g.n_local[1]; ++j)
      for (int i = 1; i <= g.n_local[0]; ++i) {
        const double x = c == 0 ? g.face(0, i) : g.centre(0, i);
        const double y = c == 1 ? g.face(1, j) : g.centre(1, j);
        const double z = c == 2 ? g.face(2, k) : g.centre(2, k);
        acc(s, f(i, j, k) - exact(x, y, z));
      }
  MPI_Allreduce(MPI_IN_PLACE, &s, 1, MPI_DOUBLE, op, d.comm());
  return mean ? std::sqrt(s / double(g.cells_global())) : s;
}
}  // namespace

double l2_error(const FluidDriver& d, int c, const std::function<double(double, double, double)>& exact) {
  return reduce_error(d, c, exact, [](double& s, double e) { s += e * e; }, MPI_SUM, true);
}

double max_error(const FluidDriver& d, int c, const std::function<double(double, double, double)>& exact) {
  return reduce_error(d, c, exact, [](double& s, double e) { s = std::max(s, std::abs(e)); }, MPI_MAX,
                      false);
}

int finish(const Context& ctx, const Metrics& metrics, double wall_seconds) {
  if (ctx.rank == 0) {
    std::filesystem::create_directories(ctx.out_dir);
    metrics.write(ctx.out_dir / "metrics.json", wall_seconds);
    for (const auto& c : metrics.checks())
      std::cout << (c.passed() ? "  ok   " : "  FAIL ") << c.name << ": " << c.value
                << " (reference " << c.reference << ", tolerance " << c.tolerance << ")\n";
    std::cout << (metrics.passed() ? "PASSED" : "FAILED") << " -> " << (ctx.out_dir / "metrics.json")
              << std::endl;
  }
  return metrics.passed() ? 0 : 1;
}

}  // namespace fsi::fluid::verify
