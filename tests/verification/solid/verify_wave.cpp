// Longitudinal wave in a slender bar (issue 4, "Wave"). A bar [0, L] x [0, a]^2 carries a
// right-moving Gaussian pulse u_x = A exp(−(X − x0)²/(2 w²)), v_x = c (X − x0)/w² u_x with
// c = √(E/ρ) (the bar velocity; w = 2a keeps the lateral-inertia (Pochhammer) correction small).
// Speed = displacement of the centroid of v_x² (over X > x0, which leaves out the small
// left-going pulse a speed mismatch sends back) divided by the time. The Gaussian holds
// wavenumbers k ≲ 2/w (spectral amplitude > e^-2), i.e. wavelengths λ ≥ π w; PD dispersion
// slows waves with kδ ~ 1, so the pulse is chosen with kδ ≤ 2δ/w ≪ 1 at the finer resolutions.
// Checks: relative speed error at the finest resolution ≤ tolerance (5%), error falling
// monotonically with refinement. Writes sweep.csv (n, m, spacing, wall time, error).
#include <cmath>
#include <fstream>

#include "fsi/solid/integrator.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
using config::Type;
const config::Section kVerify{
    "verify",
    "wave case",
    {{"resolutions", Type::IntList, "[4, 6, 8]", "", "particles across the section, coarse to fine"},
     {"horizon_factors", Type::RealList, "[3.0]", "", "m values"},
     {"section", Type::Real, "0.02", "m", "bar side a"},
     {"length", Type::Real, "0.6", "m", "bar length L"},
     {"pulse_width", Type::Real, "0.04", "m", "Gaussian σ = w"},
     {"pulse_start", Type::Real, "0.16", "m", "x0"},
     {"travel", Type::Real, "0.16", "m", "distance the pulse runs at the bar velocity"},
     {"amplitude", Type::Real, "1e-6", "m", "A"},
     {"tolerance", Type::Real, "0.05", "", "speed error at the finest resolution"},
     {"monotone_floor", Type::Real, "0.01", "",
      "errors below this count as converged in the refinement check (measure noise floor)"},
     {"check_monotone", Type::Bool, "true", "", "require the error to fall with refinement"}}};

struct Result {
  double error, speed, wall;
};

Result run_one(SolidParams p, int n, double m, const config::Table& vt) {
  const double a = vt.real("section"), L = vt.real("length"), w = vt.real("pulse_width"),
               x0 = vt.real("pulse_start"), A = vt.real("amplitude");
  p.spacing = a / n;
  p.horizon_factor = m;
  p.breaking = false;
  p.damping = 0.0;
  p.regions.clear();
  p.geometry.ops.clear();
  Shape bar;
  bar.min = {0.0, 0.0, 0.0};
  bar.max = {L, a, a};
  p.geometry.ops.push_back({bar, false});
  const double wall0 = wall_seconds();
  SolidModel s(p, MPI_COMM_WORLD);
  const double c = std::sqrt(p.youngs_modulus / p.density);
  for (std::size_t i = 0; i < std::size_t(s.n_local); ++i) {
    const double g = A * std::exp(-0.5 * std::pow((s.X0[i] - x0) / w, 2));
    s.x[i] = s.X0[i] + g;
    if (i < std::size_t(s.n_own)) s.vx[i] = c * (s.X0[i] - x0) / (w * w) * g;
  }
  VelocityVerlet v(s);
  const double T = vt.real("travel") / c;
  v.advance(T);
  double loc[2] = {0.0, 0.0}, glob[2];
  for (std::size_t i = 0; i < std::size_t(s.n_own); ++i)
    if (s.X0[i] > x0) {
      loc[0] += s.vx[i] * s.vx[i] * s.X0[i];
      loc[1] += s.vx[i] * s.vx[i];
    }
  MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double speed = (glob[0] / glob[1] - x0) / T;
  return {std::fabs(speed / c - 1.0), speed, wall_seconds() - wall0};
}
}  // namespace

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    Metrics metrics(c.scene_file);
    const SolidParams p = params_from_scene(c.scene);
    const auto ns = vt.integers("resolutions");
    const auto ms = vt.reals("horizon_factors");
    std::ofstream csv;
    if (rank == 0) {
      csv.open(c.out / "sweep.csv");
      csv << "n_section,m,spacing_m,horizon_m,wall_s,speed_error_rel,k_delta_max\n";
    }
    const double w = vt.real("pulse_width");
    for (double m : ms) {
      std::vector<double> errors;
      for (auto n : ns) {
        const Result r = run_one(p, int(n), m, vt);
        errors.push_back(r.error);
        const double h = vt.real("section") / double(n);
        if (rank == 0) {
          csv << n << "," << m << "," << h << "," << m * h << "," << r.wall << "," << r.error << ","
              << 2.0 * m * h / w << "\n";
          std::cout << "wave n=" << n << " m=" << m << " speed=" << r.speed << " error=" << r.error
                    << " wall=" << r.wall << " s\n";
        }
        metrics.value("speed_error_n" + std::to_string(n) + "_m" + std::to_string(int(m)), r.error);
      }
      const std::string tag = "_m" + std::to_string(int(m));
      metrics.add({"speed_error_finest" + tag, errors.back(), vt.real("tolerance"), 0.0, Check::Kind::AtMost});
      double monotone = 1.0;
      const double floor = vt.real("monotone_floor");
      for (std::size_t k = 1; k < errors.size(); ++k)
        if (!(errors[k] < errors[k - 1]) && !(errors[k] < floor && errors[k - 1] < floor)) monotone = 0.0;
      if (vt.boolean("check_monotone"))
        metrics.add({"error_falls_with_refinement" + tag, monotone, 1.0, 0.0, Check::Kind::AtLeast});
      else
        metrics.value("error_falls_with_refinement" + tag, monotone);
    }
    metrics.value("pulse_wavelength_min_m", 3.14159265358979 * w);
    metrics.value("surface_correction", p.surface_correction ? 1.0 : 0.0);
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
