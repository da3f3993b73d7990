// Energy conservation and stability of the solid's velocity Verlet (issue 4, "Energy").
// Undamped, unbroken free vibration of a block excited by a smooth velocity field: the secular
// drift of the total energy (mean over the last 10% of the steps vs the first 10%, which
// removes Verlet's bounded O(h²) oscillation) must stay below 1e-5 over 1e4 steps. Stability
// (issue 8): the limit the solid uses, 2/ω_max of the linearised bond operator from
// solid.dt_power_iterations power iterations — a run at 0.9x it stays bounded, a run at 1.2x
// blows up and the guard catches it; it agrees with a 4x longer power iteration within 2%.
// The Silling–Askari bound is checked to be below it (conservative), the gain
// solid_dynamic_dt_over_silling_askari is reported, and how runs at 0.9x / 1.2x of the
// Silling–Askari bound behave.
#include <cmath>
#include <numeric>

#include "fsi/solid/diagnostics.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/solid/stability.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{"verify", "energy case",
                              {{"steps", config::Type::Int, "10000", "", "steps of the conservation run"},
                               {"velocity", config::Type::Real, "0.1", "m/s", "amplitude of the initial field"},
                               {"stability_steps", config::Type::Int, "3000", "", "steps of each stability run"}}};

void excite(SolidModel& m, double a) {
  const double L = 8e-3;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    const double X = m.X0[i] / L, Y = m.Y0[i] / L, Z = m.Z0[i] / L;
    m.vx[i] = a * std::sin(3.1 * X) * std::cos(1.3 * Y);
    m.vy[i] = 0.5 * a * std::cos(2.2 * Z + 0.4);
    m.vz[i] = 0.3 * a * std::sin(1.7 * X * Y);
  }
}

// Returns true if the run blew up (guard fired) within `steps` steps at step size h.
bool blows_up(const SolidParams& p, double h, long steps, double a, double& growth) {
  SolidParams q = p;
  q.dt = h;
  q.allow_unstable_dt = true;
  SolidModel m(q, MPI_COMM_WORLD);
  excite(m, a);
  VelocityVerlet v(m);
  const double e0 = energies(m).total();
  try {
    for (long s = 0; s < steps; ++s) v.step(h);
  } catch (const BlowUpError&) {
    growth = INFINITY;
    return true;
  }
  growth = energies(m).total() / e0;
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    Metrics metrics(c.scene_file);
    SolidParams p = params_from_scene(c.scene);
    p.breaking = false;
    p.damping = 0.0;
    const double a = vt.real("velocity");

    SolidModel m(p, MPI_COMM_WORLD);
    excite(m, a);
    VelocityVerlet v(m);
    const long steps = long(vt.integer("steps"));
    std::vector<double> e(std::size_t(steps + 1));
    e[0] = energies(m).total();
    for (long s = 1; s <= steps; ++s) {
      v.step(m.dt);
      e[std::size_t(s)] = energies(m).total();
    }
    const std::size_t w = std::size_t(steps / 10);
    const double first = std::accumulate(e.begin(), e.begin() + std::ptrdiff_t(w), 0.0) / double(w);
    const double last = std::accumulate(e.end() - std::ptrdiff_t(w), e.end(), 0.0) / double(w);
    double fluct = 0.0;
    for (double x : e) fluct = std::max(fluct, std::fabs(x - e[0]) / e[0]);
    metrics.add({"energy_drift_rel", std::fabs(last - first) / first, 1e-5, 0.0, Check::Kind::AtMost});
    metrics.value("energy_oscillation_max_rel", fluct);
    metrics.value("steps", double(steps));
    metrics.value("dt_s", m.dt);

    const double dt_sa = m.dt_silling_askari;
    const double dt_sharp = m.dt_limit;  // what the solid uses
    const double dt_converged = linear_stability_dt(m, 4 * p.dt_power_iterations);
    metrics.value("dt_silling_askari_s", dt_sa);
    metrics.value("dt_sharp_s", dt_sharp);
    metrics.value("dt_sharp_4x_iterations_s", dt_converged);
    metrics.add({"sharp_limit_vs_4x_iterations", dt_sharp / dt_converged, 1.0, 0.02});
    metrics.add({"silling_askari_conservative", dt_sa / dt_sharp, 1.0, 0.0, Check::Kind::AtMost});
    metrics.value("solid_dynamic_dt_over_silling_askari", dt_sharp / dt_sa);
    const long ss = long(vt.integer("stability_steps"));
    double g09 = 0, g12 = 0, gs09 = 0, gs12 = 0;
    const bool b09 = blows_up(p, 0.9 * dt_sharp, ss, a, g09);
    const bool b12 = blows_up(p, 1.2 * dt_sharp, ss, a, g12);
    metrics.add({"stable_at_0.9_sharp_limit", b09 ? 1.0 : 0.0, 0.0, 0.0, Check::Kind::AtMost});
    metrics.add({"energy_bounded_at_0.9_sharp_limit", std::fabs(g09 - 1.0), 0.2, 0.0, Check::Kind::AtMost});
    metrics.add({"blowup_caught_at_1.2_sharp_limit", b12 ? 1.0 : 0.0, 1.0, 0.0, Check::Kind::AtLeast});
    const bool bs09 = blows_up(p, 0.9 * dt_sa, ss, a, gs09);
    const bool bs12 = blows_up(p, 1.2 * dt_sa, ss, a, gs12);
    metrics.add({"stable_at_0.9_silling_askari", bs09 ? 1.0 : 0.0, 0.0, 0.0, Check::Kind::AtMost});
    metrics.value("blew_up_at_1.2_silling_askari", bs12 ? 1.0 : 0.0);
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
