#include "fluid/run_config.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>

#include "fluid/fluid_schema.hpp"
#include "fluid/timestep.hpp"
#include "fsi/error.hpp"

namespace fsi::fluid {

fsi::config::Schema fluid_program_schema() {
  fsi::config::Schema s = fsi::config::common_schema();
  for (const auto& sec : fluid_schema()) s.push_back(sec);
  return s;
}

RunConfig read_run_config(const fsi::config::Scene& scene) {
  RunConfig c;
  const auto f = scene.table("fluid");
  const auto b = scene.table("fluid.bc");
  const auto grid = f.integers("grid");
  const auto length = f.reals("length");
  if (grid.size() != 3) f.fail("grid", "needs three cell counts [nx, ny, nz]");
  const bool two_d = grid[2] == 1;
  if (length.size() != 3 && !(two_d && length.size() == 2))
    f.fail("length", two_d ? "needs [Lx, Ly] (2D, nz = 1: Lz = Lx/nx is set) or [Lx, Ly, Lz] in m"
                           : "needs three lengths [Lx, Ly, Lz] in m");
  for (int d = 0; d < 3; ++d) {
    if (grid[d] > 1 << 24) f.fail("grid", "more than 2^24 cells along one direction");
    c.cells[d] = int(grid[d]);
  }
  const double dx = length[0] / c.cells[0];
  for (int d = 0; d < 3; ++d) c.length[d] = d < int(length.size()) ? length[d] : dx;
  for (int d = 1; d < 3; ++d)
    if (std::abs(c.length[d] / c.cells[d] - dx) > 1e-12 * dx) {
      std::string m = "the grid must be uniform (Lx/nx = Ly/ny = Lz/nz); got spacings " + std::to_string(dx) +
                      " and " + std::to_string(c.length[d] / c.cells[d]);
      if (d == 2 && two_d) m += ". For a 2D case (nz = 1) give length = [Lx, Ly]: Lz = Lx/nx is then set";
      f.fail("length", m);
    }
  c.settings.nu = f.real("nu");
  c.settings.rho = f.real("rho");
  c.settings.diffusion = f.string("diffusion") == "implicit" ? Diffusion::Implicit : Diffusion::Explicit;
  const std::string forcing = f.string("forcing");
  c.settings.forcing = forcing == "flow-rate"           ? Forcing::FlowRate
                       : forcing == "pressure-gradient" ? Forcing::PressureGradient
                                                        : Forcing::None;
  c.settings.bulk_velocity = f.real("bulk_velocity");
  c.settings.pressure_gradient = f.real("pressure_gradient");
  c.settings.flow_dir = 0;
  c.init.kind = parse_init_kind(f.string("init"));
  c.init.velocity = f.real("init_velocity");
  c.dt = f.real("dt");
  c.cfl = f.real("cfl");
  c.max_dt = f.real("max_dt");
  c.allow_unstable_dt = f.boolean("allow_unstable_dt");
  c.end_time = f.real("end_time");
  if (c.end_time == 0.0) c.end_time = scene.table("run").real("end_time");
  c.steps = f.integer("steps");
  c.steady_tolerance = f.real("steady_tolerance");
  const auto dec = f.integers("decomposition");
  if (dec.size() != 2) f.fail("decomposition", "needs two rank counts [P1, P2] (0 = automatic)");
  c.decomposition = {int(dec[0]), int(dec[1])};
  c.divergence_limit = f.real("divergence_limit");
  c.history_every = int(f.integer("history_every"));
  const std::string fftw = f.string("fftw");
  c.fftw_flags = fftw == "estimate" ? FFTW_ESTIMATE : fftw == "patient" ? FFTW_PATIENT : FFTW_MEASURE;

  static const char* faces[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
  const InflowProfile profile =
      b.string("inflow_profile") == "uniform" ? InflowProfile::Uniform : InflowProfile::Poiseuille;
  const OutflowKind outflow =
      b.string("outflow") == "convective" ? OutflowKind::Convective : OutflowKind::ZeroGradient;
  for (int i = 0; i < 6; ++i) {
    FaceBc& fb = c.bc.face[i];
    fb.kind = parse_bc_kind(b.string(faces[i]));
    const auto vel = b.reals(std::string(faces[i]) + "_velocity");
    if (vel.size() != 3) b.fail(std::string(faces[i]) + "_velocity", "needs three components");
    for (int d = 0; d < 3; ++d) fb.wall_velocity[d] = vel[d];
    if (vel[i / 2] != 0.0)
      b.fail(std::string(faces[i]) + "_velocity",
             "a wall moves only tangentially: the normal component must be 0");
    fb.profile = profile;
    fb.bulk_velocity = c.settings.bulk_velocity;
    fb.outflow = outflow;
  }
  c.bc.outflow_flux_correction = b.boolean("outflow_flux_correction");
  // The divergence guard's U: the flow's own scale (bulk, else a moving wall, else the initial
  // vortex), so that a lid-driven cavity at rest is judged by its lid speed.
  c.velocity_scale = f.real("velocity_scale");
  if (c.velocity_scale == 0.0) {
    c.velocity_scale = std::abs(c.settings.bulk_velocity);
    if (c.velocity_scale == 0.0)
      c.velocity_scale = std::max(wall_velocity_sum(c.bc),
                                  c.init.kind == InitKind::Rest ? 0.0 : std::abs(c.init.velocity));
    if (c.velocity_scale == 0.0) c.velocity_scale = 1.0;
  }
  c.bc.check();
  if (c.bc.has_inflow() && !c.bc.has_outflow())
    b.fail("x_hi", "an inflow needs an outflow face somewhere (mass must leave the box)");
  if (c.bc.has_inflow() && c.bc.at(0, 0).kind != BcKind::Inflow)
    b.fail("x_lo", "inflow is supported on x_lo only (the flow direction is +x)");
  if (c.settings.forcing != Forcing::None && !c.bc.periodic(0))
    f.fail("forcing", "flow-rate / pressure-gradient forcing drives a channel periodic in x; "
                      "x_lo/x_hi are not periodic (use inflow/outflow, or make x periodic)");
  if (c.settings.forcing == Forcing::FlowRate && c.settings.bulk_velocity == 0.0)
    f.fail("bulk_velocity", "forcing = \"flow-rate\" needs a nonzero bulk_velocity");

  const auto run = scene.table("run");
  c.name = run.string("name");
  const auto out = scene.table("output");
  c.history = out.boolean("history");
  c.progress_interval = out.real("progress_interval");
  c.fields_every = out.integer("fields_every");
  const auto cp = scene.table("checkpoint");
  c.checkpoint_every = cp.integer("every");
  c.checkpoint_on_stop = cp.boolean("on_stop");
  c.checkpoint_keep = int(cp.integer("keep"));
  if (c.steps == 0 && c.end_time <= 0.0)
    f.fail("end_time", "set fluid.end_time (or run.end_time) > 0 or fluid.steps > 0");
  return c;
}

}  // namespace fsi::fluid
