// Quasi-static solid (issue 8), "equals the damped-dynamic equilibrium" and "convergence".
// The scene's body (a clamped block with a traction on its free face, or a clamped cantilever
// under a uniform side load: configs/verification/solid_qs_*.toml) is
//   1. relaxed by damped velocity Verlet (the dynamic mode, mass damping solid.damping near
//      critical for the lowest mode) until the relative force residual is below
//      verify.dynamic_residual — the independent reference;
//   2. solved by each quasi-static method at solid.quasi_static.tolerance: the displacement
//      must equal the dynamic one within verify.tolerance (1e-6) relative (max-norm of the
//      difference over the max-norm of the displacement);
//   3. convergence: the error against a verify.reference_tolerance solution (above the relative
//      residual's round-off floor: ~1e-12 for the block, ~3e-10 for the cantilever, whose load
//      is small against its bond forces) at tolerances 1e-4 … 1e-8 (the error
//      must fall with the tolerance, error/tolerance reported), bond passes cold and warm
//      (load +1%), and a repeated window with an unchanged load is skipped;
//   4. decomposition: on P > 1 ranks, every rank also solves the scene on MPI_COMM_SELF; the
//      displacements must agree within 10 × the tolerance (reductions differ in order).
#include <algorithm>
#include <cmath>

#include "fsi/solid/equilibrium.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/solid/quasi_static.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{
    "verify",
    "quasi-static equilibrium case",
    {{"dynamic_residual", config::Type::Real, "1e-10", "", "stop the damped dynamic run at this ‖r‖/‖f_ext‖"},
     {"dynamic_max_steps", config::Type::Int, "200000", "", "cap on the damped dynamic run"},
     {"tolerance", config::Type::Real, "1e-6", "", "QS vs dynamic displacement, relative"},
     {"tolerances", config::Type::RealList, "[1e-4, 1e-6, 1e-8]", "", "convergence sweep"},
     {"reference_tolerance", config::Type::Real, "1e-11", "", "tolerance of the sweep's reference solution (above "
                                                             "the residual's round-off floor)"}}};

double max_displacement(const SolidModel& m) {
  double d = 0.0;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    d = std::max({d, std::fabs(m.x[i] - m.X0[i]), std::fabs(m.y[i] - m.Y0[i]), std::fabs(m.z[i] - m.Z0[i])});
  double g = 0.0;
  MPI_Allreduce(&d, &g, 1, MPI_DOUBLE, MPI_MAX, m.comm);
  return g;
}

// max |x_a − x_b| over particles (same decomposition).
double max_difference(const SolidModel& a, const SolidModel& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < std::size_t(a.n_own); ++i)
    d = std::max({d, std::fabs(a.x[i] - b.x[i]), std::fabs(a.y[i] - b.y[i]), std::fabs(a.z[i] - b.z[i])});
  double g = 0.0;
  MPI_Allreduce(&d, &g, 1, MPI_DOUBLE, MPI_MAX, a.comm);
  return g;
}

struct Solved {
  long passes = 0;
  double seconds = 0.0;
};

Solved solve_qs(QuasiStatic& qs, double t1) {
  const double w0 = wall_seconds();
  qs.advance(t1);
  return {qs.stats().passes_last, wall_seconds() - w0};
}

SolidParams with(SolidParams p, QuasiStaticParams::Method method, double tol) {
  p.quasi_static = true;
  p.qs.method = method;
  p.qs.tolerance = tol;
  p.breaking = false;
  return p;
}
}  // namespace

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    int nranks = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &nranks);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    Metrics metrics(c.scene_file);
    SolidParams p = params_from_scene(c.scene);
    p.breaking = false;
    const double tol = p.qs.tolerance;

    // 1. Damped dynamics to rest.
    SolidParams pd = p;
    pd.quasi_static = false;
    SolidModel dyn(pd, MPI_COMM_WORLD);
    VelocityVerlet verlet(dyn);
    std::array<std::vector<double>, 3> r;
    for (auto& v : r) v.assign(std::size_t(dyn.n_own), 0.0);
    const double load = std::sqrt(external_load_norm2(dyn));
    const double target = vt.real("dynamic_residual");
    const long max_steps = long(vt.integer("dynamic_max_steps"));
    long steps = 0;
    double res = 1.0;
    const double wd = wall_seconds();
    while (steps < max_steps) {
      for (int k = 0; k < 50; ++k) verlet.step(dyn.dt);
      steps += 50;
      res = std::sqrt(equilibrium_residual(dyn, r)) / load;
      if (res < target) break;
    }
    metrics.value("dynamic_steps", double(steps));
    metrics.value("dynamic_seconds", wall_seconds() - wd);
    metrics.add({"dynamic_residual_reached", res, target, 0.0, Check::Kind::AtMost});
    const double umax = max_displacement(dyn);
    metrics.value("max_displacement_m", umax);

    // 2. Each quasi-static method against it.
    for (auto [name, method] : {std::pair{"newton_cg", QuasiStaticParams::Method::NewtonCg},
                                std::pair{"adr", QuasiStaticParams::Method::Adr}}) {
      SolidModel m(with(p, method, tol), MPI_COMM_WORLD);
      QuasiStatic qs(m);
      const Solved cold = solve_qs(qs, 1.0);
      metrics.add({std::string(name) + "_vs_dynamic_rel", max_difference(m, dyn) / umax, vt.real("tolerance"), 0.0,
                   Check::Kind::AtMost});
      metrics.value(std::string(name) + "_passes_cold", double(cold.passes));
      metrics.value(std::string(name) + "_seconds_cold", cold.seconds);
      // Unchanged load: skipped.
      qs.advance(2.0);
      metrics.add({std::string(name) + "_unchanged_load_skipped", double(qs.stats().skipped), 1.0, 0.0,
                   Check::Kind::AtLeast});
      // Load +1%: warm start.
      for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
        m.ex[i] *= 1.01;
        m.ey[i] *= 1.01;
        m.ez[i] *= 1.01;
      }
      const Solved warm = solve_qs(qs, 3.0);
      metrics.value(std::string(name) + "_passes_warm", double(warm.passes));
      metrics.value(std::string(name) + "_seconds_warm", warm.seconds);
    }

    // 3. Error against the tolerance (Newton–CG, the default), cold start.
    SolidModel ref(with(p, QuasiStaticParams::Method::NewtonCg, vt.real("reference_tolerance")), MPI_COMM_WORLD);
    QuasiStatic qref(ref);
    qref.advance(1.0);
    double prev_err = INFINITY;
    bool monotone = true;
    for (double t : vt.reals("tolerances")) {
      SolidModel m(with(p, QuasiStaticParams::Method::NewtonCg, t), MPI_COMM_WORLD);
      QuasiStatic qs(m);
      qs.advance(1.0);
      const double err = max_difference(m, ref) / max_displacement(ref);
      char key[64];
      std::snprintf(key, sizeof key, "newton_cg_tol_%.0e", t);
      metrics.value(std::string(key) + "_error_rel", err);
      metrics.value(std::string(key) + "_error_over_tol", err / t);
      metrics.value(std::string(key) + "_passes", double(qs.stats().passes_last));
      monotone = monotone && err <= prev_err;
      prev_err = err;
    }
    metrics.add({"error_falls_with_tolerance", monotone ? 1.0 : 0.0, 1.0, 0.0, Check::Kind::AtLeast});
    metrics.add({"error_at_smallest_tolerance_over_tol", prev_err / vt.reals("tolerances").back(), 10.0, 0.0,
                 Check::Kind::AtMost});

    // 4. Decomposition.
    if (nranks > 1) {
      SolidModel par(with(p, QuasiStaticParams::Method::NewtonCg, tol), MPI_COMM_WORLD);
      SolidModel ser(with(p, QuasiStaticParams::Method::NewtonCg, tol), MPI_COMM_SELF);
      QuasiStatic qp(par), qser(ser);
      qp.advance(1.0);
      qser.advance(1.0);
      double d = 0.0;
      for (std::size_t i = 0; i < std::size_t(par.n_own); ++i) {
        const auto g = std::size_t(par.gid[i]);
        d = std::max({d, std::fabs(par.x[i] - ser.x[g]), std::fabs(par.y[i] - ser.y[g]),
                      std::fabs(par.z[i] - ser.z[g])});
      }
      double gd = 0.0;
      MPI_Allreduce(&d, &gd, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
      metrics.add({"ranks_vs_serial_rel", gd / max_displacement(ser), 10.0 * tol, 0.0, Check::Kind::AtMost});
      metrics.value("ranks", double(nranks));
    }
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
