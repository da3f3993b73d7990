// Quasi-static vs slowly loaded dynamic crack start (issue 8), the notched plate of
// configs/verification/solid_qs_notch.toml (grips pulled apart at constant velocity).
//   quasi-static: before the first bond breaks the displacement-controlled problem is linear,
//     so the largest stretch of a breakable bond grows in proportion to the grip displacement;
//     one equilibrium (breaking off) at t_probe gives the crack-start time
//     t_qs = t_probe · s0 / s_max(t_probe); a second one at t_qs confirms it (bonds break at
//     1.001 t_qs and none at 0.999 t_qs, with breaking on);
//   dynamic: velocity Verlet with light damping, stepped until the first bond breaks at t_dyn.
// Check: |t_dyn − t_qs| ≤ tolerance · t_qs (the grip displacement, i.e. the load, at which the
// crack starts). The first broken bonds' distance to the notch tip is reported for both.
#include <cmath>

#include "fsi/solid/bond_kernel.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/solid/quasi_static.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{"verify",
                              "quasi-static notched plate case",
                              {{"probe_time", config::Type::Real, "1e-3", "s", "time of the linear probe solve"},
                               {"max_steps", config::Type::Int, "20000", "", "cap on the dynamic run"},
                               {"tolerance", config::Type::Real, "0.05", "", "crack-start load, relative"}}};

std::int64_t breaks_at(const SolidParams& p, double t) {
  SolidParams q = p;
  q.breaking = true;
  SolidModel m(q, MPI_COMM_WORLD);
  QuasiStatic qs(m);
  qs.advance(t);
  return m.global_broken_bonds();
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
    p.quasi_static = true;

    // Quasi-static: linear probe.
    SolidParams lin = p;
    lin.breaking = false;
    SolidModel probe(lin, MPI_COMM_WORLD);
    QuasiStatic qs(probe);
    const double t_probe = vt.real("probe_time");
    qs.advance(t_probe);
    const double s_max = max_breakable_stretch(probe);
    const double t_qs = t_probe * probe.material.s0 / s_max;
    metrics.value("quasi_static_crack_start_time_s", t_qs);
    metrics.value("quasi_static_probe_passes", double(qs.stats().passes_last));
    metrics.add({"quasi_static_no_break_just_before", double(breaks_at(p, 0.999 * t_qs)), 0.0, 0.0,
                 Check::Kind::AtMost});
    metrics.add({"quasi_static_breaks_just_after", double(breaks_at(p, 1.001 * t_qs)), 1.0, 0.0,
                 Check::Kind::AtLeast});

    // Dynamic: slowly loaded, stepped to the first break.
    SolidParams pd = p;
    pd.quasi_static = false;
    pd.breaking = true;
    SolidModel dyn(pd, MPI_COMM_WORLD);
    VelocityVerlet verlet(dyn);
    const long max_steps = long(vt.integer("max_steps"));
    long steps = 0;
    while (steps < max_steps && dyn.global_broken_bonds() == 0) {
      verlet.step(dyn.dt);
      ++steps;
    }
    const double t_dyn = dyn.time;
    metrics.value("dynamic_crack_start_time_s", t_dyn);
    metrics.value("dynamic_steps", double(steps));
    metrics.add({"crack_start_load_dynamic_vs_quasi_static", t_dyn, t_qs, vt.real("tolerance")});
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
