// Quasi-static cantilever against Euler–Bernoulli (issue 8). The scene's beam (length L from
// the clamp face, square section h, configs/verification/solid_qs_beam.toml):
//   1. axial pull: traction σ on the end layer; E_eff = σ / ε with ε the mean axial strain of
//      the middle third (away from the clamp and the loaded end) — the PD beam's measured
//      effective modulus (surface effects included, with the scene's surface-correction setting);
//   2. uniform side load f (N/m^3, q = f h² per length): the tip deflection (mean y displacement
//      of the end layer) against δ_EB = q L⁴ / (8 E_eff I), I = h⁴/12, within verify.tolerance.
// The Timoshenko shear term (≈ (E/(3κG)) (h/L)², 1% at L/h = 10) is reported, not corrected for.
#include <cmath>

#include "fsi/solid/quasi_static.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{"verify",
                              "cantilever case",
                              {{"length", config::Type::Real, "0.06", "m", "beam length from the clamp face"},
                               {"section", config::Type::Real, "0.006", "m", "square section side"},
                               {"side_force_density", config::Type::Real, "2e5", "N/m^3", "uniform side load"},
                               {"axial_stress", config::Type::Real, "1e5", "Pa", "end traction of the pull"},
                               {"tolerance", config::Type::Real, "0.05", "", "tip deflection vs Euler–Bernoulli"}}};

// Mean of component c of the displacement over particles with |X − x_at| < Δ/2 (all ranks).
double mean_displacement(const SolidModel& m, double x_at, int c) {
  double loc[2] = {0.0, 0.0}, g[2];
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    if (std::fabs(m.X0[i] - x_at) >= 0.5 * m.params.spacing) continue;
    loc[0] += c == 0 ? m.x[i] - m.X0[i] : c == 1 ? m.y[i] - m.Y0[i] : m.z[i] - m.Z0[i];
    loc[1] += 1.0;
  }
  MPI_Allreduce(loc, g, 2, MPI_DOUBLE, MPI_SUM, m.comm);
  return g[0] / g[1];
}

long solve(SolidModel& m, const std::vector<double>& fx, const std::vector<double>& fy) {
  QuasiStatic qs(m);
  const std::vector<double> fz(fx.size(), 0.0);
  qs.set_external_force(fx, fy, fz);
  qs.advance(1.0);
  return qs.stats().passes_last;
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
    const double L = vt.real("length"), h = vt.real("section"), d = p.spacing;
    const double x_end = L - 0.5 * d;  // centre of the end layer

    // 1. Axial pull.
    SolidModel pull(p, MPI_COMM_WORLD);
    std::vector<double> fx(std::size_t(pull.n_own), 0.0), fy(fx.size(), 0.0);
    const double sigma = vt.real("axial_stress");
    for (std::size_t i = 0; i < fx.size(); ++i)
      if (std::fabs(pull.X0[i] - x_end) < 0.5 * d) fx[i] = sigma / d;
    const long passes_axial = solve(pull, fx, fy);
    const double xa = L / 3.0 + 0.5 * d, xb = 2.0 * L / 3.0 + 0.5 * d;
    const double strain = (mean_displacement(pull, xb, 0) - mean_displacement(pull, xa, 0)) / (xb - xa);
    const double e_eff = sigma / strain;
    metrics.value("effective_modulus_pa", e_eff);
    metrics.value("effective_modulus_over_E", e_eff / p.youngs_modulus);
    metrics.value("surface_correction", p.surface_correction ? 1.0 : 0.0);
    metrics.value("passes_axial", double(passes_axial));

    // 2. Uniform side load.
    SolidModel bend(p, MPI_COMM_WORLD);
    const double f = vt.real("side_force_density");
    std::fill(fx.begin(), fx.end(), 0.0);
    for (std::size_t i = 0; i < fy.size(); ++i) fy[i] = bend.motion[i] == Motion::Free ? f : 0.0;
    const double w0 = wall_seconds();
    const long passes_bend = solve(bend, fx, fy);
    metrics.value("passes_bending", double(passes_bend));
    metrics.value("seconds_bending", wall_seconds() - w0);
    const double tip = mean_displacement(bend, x_end, 1);
    const double q = f * h * h, I = h * h * h * h / 12.0;
    const double eb = q * L * L * L * L / (8.0 * e_eff * I);
    metrics.add({"tip_deflection_vs_euler_bernoulli", tip, eb, vt.real("tolerance")});
    metrics.value("tip_deflection_m", tip);
    metrics.value("euler_bernoulli_nominal_E_m", q * L * L * L * L / (8.0 * p.youngs_modulus * I));
    metrics.value("aspect_ratio", L / h);
    // Timoshenko: δ_s/δ_b = 4 E I / (κ G A L²), ν = 1/4, κ = 5/6.
    metrics.value("timoshenko_shear_fraction", 4.0 * e_eff * I / ((5.0 / 6.0) * (e_eff / 2.5) * h * h * L * L));
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
