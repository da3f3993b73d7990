// Static bar in tension, damped to equilibrium (issue 4, "Static bar"). A bar of n_x x n x n
// particles along x is clamped over its first δ at x = 0 and pulled by a body force density on
// its last δ so that the nominal stress is σ0 = F/A. Mass-proportional damping α = 2 ω1
// (ω1 = π c / 2L, the clamped-free fundamental) lets it settle. Interior modulus: σ_xx of the
// interior particles (≥ δ from every surface and in the middle third of the length; particle
// stress of DESIGN.md §4) over ε_xx, the slope of their mean u_x against X. Reference: E. The
// lattice sum of the m = 3 family gives E_100 = 0.9974 E (computed in the test as well), so 3%
// is the discretisation error of the PMB lattice, not of the relaxation. The variants are
// checked against their own infinite-lattice modulus E_100 (the lattice sum below, of the
// stencil each variant builds) within tolerance_lattice = 0.5%: m = 3, partial-volume weights
// (E_100 = 1.077 E) and m = 4 (E_100 = 0.926 E: the PMB micromodulus is calibrated on the
// continuum, not on the lattice); what remains is the relaxation and the finite bar (measured
// ≤ 0.06%). Surface correction: without it the δ-wide soft surface layer makes the apparent bar
// modulus σ0/ε_xx 14% low (60% of this 10-particle section lies within δ of a surface). With it
// the bar must come closer to E_100 than without and within tolerance_bar_corrected = 6% of it:
// measured +5.5% — the energy-based correction factors are calibrated under extension along
// each axis with free lateral contraction ignored, so it overstiffens a thin bar in uniaxial
// stress; the bound keeps that known overshoot from growing. The corrected interior modulus
// stays within tolerance of E (measured +1.4%).
#include <cmath>

#include "fsi/solid/diagnostics.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
using config::Type;
const config::Section kVerify{"verify",
                              "static bar case",
                              {{"length_particles", Type::Int, "30", "", "n_x"},
                               {"section_particles", Type::Int, "10", "", "n"},
                               {"stress", Type::Real, "1e5", "Pa", "nominal stress σ0"},
                               {"steps", Type::Int, "1000", "", "damped steps"},
                               {"tolerance", Type::Real, "0.03", "", "interior modulus vs E (E_100)"},
                               {"tolerance_lattice", Type::Real, "0.005", "",
                                "interior modulus of each variant vs its lattice E_100"},
                               {"tolerance_bar_corrected", Type::Real, "0.06", "",
                                "bar modulus with surface correction vs E_100"}}};

struct Result {
  double e_interior, e_bar, lateral, kinetic_ratio;
};

Result run_case(SolidParams p, const config::Table& vt) {
  const int nx = int(vt.integer("length_particles")), n = int(vt.integer("section_particles"));
  const double h = p.spacing, L = nx * h, a = n * h, delta = p.horizon_factor * h;
  p.geometry.ops.clear();
  p.regions.clear();
  Shape bar;
  bar.max = {L, a, a};
  p.geometry.ops.push_back({bar, false});
  Region clamp;
  clamp.kind = Region::Kind::Clamp;
  clamp.shape.max = {delta, a, a};
  // Load: σ0 A spread over the last δ of the bar (the particles with X > L − δ).
  const int load_layers = int(std::floor(p.horizon_factor + 1e-9));
  Region load;
  load.kind = Region::Kind::Load;
  load.shape.min = {L - load_layers * h, 0.0, 0.0};
  load.shape.max = {L, a, a};
  load.force_density = {vt.real("stress") * a * a / (load_layers * h * a * a), 0.0, 0.0};
  p.regions = {clamp, load};
  p.breaking = false;
  const double c = std::sqrt(p.youngs_modulus / p.density);
  p.damping = 2.0 * 3.14159265358979 * c / (2.0 * L);
  SolidModel m(p, MPI_COMM_WORLD);
  VelocityVerlet v(m);
  for (long s = 0; s < long(vt.integer("steps")); ++s) v.step(m.dt);
  const Energies e = energies(m);
  std::vector<double> sigma, smax;
  particle_stress(m, sigma, smax);
  // Interior particles: least-squares slope of u_x vs X, mean stresses.
  const int lo = int(std::ceil(p.horizon_factor - 1e-9)), hi = n - 1 - lo;
  double loc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    const auto& ix = m.lattice.index[std::size_t(m.gid[i])];
    if (ix[1] < lo || ix[1] > hi || ix[2] < lo || ix[2] > hi) continue;
    if (m.X0[i] < L / 3.0 || m.X0[i] > 2.0 * L / 3.0) continue;
    const double X = m.X0[i], u = m.x[i] - m.X0[i];
    loc[0] += 1;
    loc[1] += X;
    loc[2] += X * X;
    loc[3] += u;
    loc[4] += X * u;
    loc[5] += sigma[9 * i];
    loc[6] += 0.5 * (sigma[9 * i + 4] + sigma[9 * i + 8]);
  }
  double g[8];
  MPI_Allreduce(loc, g, 8, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double slope = (g[0] * g[4] - g[1] * g[3]) / (g[0] * g[2] - g[1] * g[1]);
  const double sxx = g[5] / g[0], syy = g[6] / g[0];
  return {sxx / slope, vt.real("stress") / slope, syy / sxx, e.kinetic / std::max(e.elastic, 1e-300)};
}

// E along a lattice axis of the infinite lattice (cubic symmetry, Cauchy relation C44 = C12):
// C11 = ½ c V Σ ω ξ_x⁴/|ξ|³, C12 = ½ c V Σ ω ξ_x² ξ_y²/|ξ|³, E_100 = (C11 − C12)(C11 + 2 C12)/(C11 + C12).
double lattice_e100(const Stencil& s, double c, double spacing) {
  const double V = spacing * spacing * spacing;
  double c11 = 0, c12 = 0;
  for (std::size_t o = 0; o < s.size(); ++o) {
    const double L = s.length[o], x = s.offset[o][0] * spacing, y = s.offset[o][1] * spacing;
    c11 += 0.5 * c * V * s.weight[o] * x * x * x * x / (L * L * L);
    c12 += 0.5 * c * V * s.weight[o] * x * x * y * y / (L * L * L);
  }
  return (c11 - c12) * (c11 + 2 * c12) / (c11 + c12);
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
    p.partial_volume = false;
    p.surface_correction = false;
    p.horizon_factor = 3.0;
    const Result base = run_case(p, vt);
    const double E = p.youngs_modulus;
    metrics.add({"interior_modulus_m3", base.e_interior, E, vt.real("tolerance"), Check::Kind::RelDiff});
    metrics.add({"settled_kinetic_over_elastic", base.kinetic_ratio, 1e-3, 0.0, Check::Kind::AtMost});
    metrics.value("lateral_over_axial_stress_m3", base.lateral);
    metrics.value("bar_modulus_m3_rel", base.e_bar / E);
    const double tol = vt.real("tolerance");
    auto lattice = [&](const SolidParams& variant) {
      SolidModel probe(variant, MPI_COMM_SELF);
      return lattice_e100(probe.stencil, probe.material.c, variant.spacing);
    };
    const double tol_lattice = vt.real("tolerance_lattice");
    const double e100_m3 = lattice(p);
    metrics.value("lattice_sum_E100_m3_rel", e100_m3 / E);
    metrics.add({"interior_modulus_m3_vs_E100", base.e_interior, e100_m3, tol_lattice, Check::Kind::RelDiff});
    SolidParams q = p;
    q.surface_correction = true;
    const Result corr = run_case(q, vt);
    metrics.add({"interior_modulus_m3_corrected", corr.e_interior, E, tol, Check::Kind::RelDiff});
    metrics.add({"bar_modulus_m3_corrected_vs_E100", corr.e_bar, e100_m3, vt.real("tolerance_bar_corrected"),
                 Check::Kind::RelDiff});
    metrics.add({"bar_modulus_error_corrected_vs_uncorrected", std::abs(corr.e_bar / e100_m3 - 1.0),
                 std::abs(base.e_bar / e100_m3 - 1.0), 0.0, Check::Kind::AtMost});
    metrics.value("interior_modulus_m3_corrected_rel", corr.e_interior / E);
    metrics.value("bar_modulus_m3_corrected_rel", corr.e_bar / E);
    q = p;
    q.partial_volume = true;
    const Result pv = run_case(q, vt);
    const double e100_pv = lattice(q);
    metrics.add({"interior_modulus_m3_partial_volume_vs_E100", pv.e_interior, e100_pv, tol_lattice, Check::Kind::RelDiff});
    metrics.value("interior_modulus_m3_partial_volume_rel", pv.e_interior / E);
    metrics.value("lattice_sum_E100_m3_partial_volume_rel", e100_pv / E);
    q = p;
    q.horizon_factor = 4.0;
    const Result m4 = run_case(q, vt);
    const double e100_m4 = lattice(q);
    metrics.add({"interior_modulus_m4_vs_E100", m4.e_interior, e100_m4, tol_lattice, Check::Kind::RelDiff});
    metrics.value("interior_modulus_m4_rel", m4.e_interior / E);
    metrics.value("lattice_sum_E100_m4_rel", e100_m4 / E);
    metrics.value("bar_modulus_m4_rel", m4.e_bar / E);
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    if (rank == 0)
      std::cout << "interior E/E0: m3 " << base.e_interior / E << ", m3+pv " << pv.e_interior / E << ", m4 "
                << m4.e_interior / E << "; bar E/E0: m3 " << base.e_bar / E << ", m3+corr " << corr.e_bar / E
                << "\n";
    return metrics.passed();
  });
}
