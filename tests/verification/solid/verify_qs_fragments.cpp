// Quasi-static fragments (issue 8): a body cut free by breaking is detected (connectivity to
// the clamp over intact bonds) and removed or stepped dynamically, and reported. The scene's
// two blocks are joined by a neck (configs/verification/solid_qs_fragments.toml); the first
// window breaks the neck. Checks:
//   - every particle of block B (x > neck end) is cut free and no particle of block A is;
//   - mass is accounted for: cut free + remaining particles = all particles, and the reported
//     eroded volume × ρ (remove) or fragment count (dynamic) matches the particles marked;
//   - remove: eroded particles send no markers; dynamic: none is eroded and the fragments
//     keep their markers;
//   - the remaining body is in equilibrium (the last solve converged; nothing left to break);
//   - dynamic: over verify.dynamic_windows further windows of verify.dynamic_window s the
//     fragments move under their load: their centre of mass follows Newton's second law for
//     the total external force on them (bond forces inside the fragments cancel pairwise),
//     x_c(t) = x_c0 + v_c0 t + a t²/2 undamped, or the exponential law with solid.damping α
//     (velocity Verlet integrates the centre of mass exactly when α = 0).
#include <cmath>

#include "fsi/solid/markers.hpp"
#include "fsi/solid/quasi_static.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{
    "verify",
    "fragments case",
    {{"neck_min_x", config::Type::Real, "0.006", "m", "neck start"},
     {"neck_max_x", config::Type::Real, "0.009", "m", "neck end"},
     {"dynamic_windows", config::Type::Int, "3", "", "fragments = dynamic: windows after the break"},
     {"dynamic_window", config::Type::Real, "1e-4", "s", "fragments = dynamic: their length"},
     {"dynamic_tolerance", config::Type::Real, "1e-9", "", "centre-of-mass displacement, relative"}}};

struct Com {
  double n = 0.0, x[3] = {0, 0, 0}, v[3] = {0, 0, 0}, f[3] = {0, 0, 0};  // count, Σx, Σv, Σ f_ext
};
Com fragment_com(const SolidModel& m) {
  double loc[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, g[10];
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    if (m.motion[i] != Motion::Fragment) continue;
    const double e[10] = {1.0, m.x[i], m.y[i], m.z[i], m.vx[i], m.vy[i], m.vz[i], m.ex[i], m.ey[i], m.ez[i]};
    for (int k = 0; k < 10; ++k) loc[k] += e[k];
  }
  MPI_Allreduce(loc, g, 10, MPI_DOUBLE, MPI_SUM, m.comm);
  Com c;
  c.n = g[0];
  for (int k = 0; k < 3; ++k) {
    c.x[k] = g[1 + k] / g[0];
    c.v[k] = g[4 + k] / g[0];
    c.f[k] = g[7 + k];
  }
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    Metrics metrics(c.scene_file);
    SolidModel m(params_from_scene(c.scene), MPI_COMM_WORLD);
    const bool dynamic = m.params.qs.fragments == QuasiStaticParams::Fragments::Dynamic;
    const Motion cut = dynamic ? Motion::Fragment : Motion::Eroded;
    QuasiStatic qs(m);
    qs.advance(1e-3);
    const auto& st = qs.stats();
    const double neck0 = vt.real("neck_min_x"), neck1 = vt.real("neck_max_x");
    // Local counts: B particles not cut free, A particles cut free, cut free, remaining, eroded;
    // eroded mass; markers on eroded / on fragment particles.
    double loc[8] = {0, 0, 0, 0, 0, 0, 0, 0}, g[8];
    const double particle_mass = m.material.density * m.volume;
    for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
      const bool is_cut = m.motion[i] == cut;
      if (m.X0[i] > neck1 && !is_cut) loc[0] += 1.0;
      if (m.X0[i] < neck0 && is_cut) loc[1] += 1.0;
      (is_cut ? loc[2] : loc[3]) += 1.0;
      if (m.motion[i] == Motion::Eroded) {
        loc[4] += 1.0;
        loc[5] += particle_mass;
      }
    }
    SurfaceMarkers mk;
    update_markers(m, mk);
    for (auto p : mk.particle) {
      loc[6] += m.motion[std::size_t(p)] == Motion::Eroded ? 1.0 : 0.0;
      loc[7] += m.motion[std::size_t(p)] == Motion::Fragment ? 1.0 : 0.0;
    }
    MPI_Allreduce(loc, g, 8, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    const double total = double(m.lattice.size());
    metrics.add({"block_b_not_cut_free", g[0], 0.0, 0.0, Check::Kind::AtMost});
    metrics.add({"block_a_cut_free", g[1], 0.0, 0.0, Check::Kind::AtMost});
    metrics.add({"block_b_cut_free", g[2], 1.0, 0.0, Check::Kind::AtLeast});
    metrics.add({"particles_accounted", g[2] + g[3], total, 0.0, Check::Kind::AbsDiff});
    metrics.add({"eroded_count_reported", double(st.eroded_particles), g[4], 0.0, Check::Kind::AbsDiff});
    metrics.add({"eroded_mass_vs_reported_volume", g[5], st.eroded_volume * m.material.density, 1e-12});
    metrics.add({"markers_on_eroded_particles", g[6], 0.0, 0.0, Check::Kind::AtMost});
    metrics.add({"final_solve_residual", st.residual_last, m.params.qs.tolerance, 0.0, Check::Kind::AtMost});
    metrics.add({"break_cap_hits", double(st.break_cap_hits), 0.0, 0.0, Check::Kind::AtMost});
    metrics.value("cut_free_particles", g[2]);
    metrics.value("eroded_volume_m3", st.eroded_volume);
    metrics.value("broken_bonds", double(m.global_broken_bonds()));
    metrics.value("break_rounds", double(st.break_rounds_last));
    metrics.value("bond_passes", double(st.passes_last));
    if (dynamic) {
      metrics.add({"eroded_particles_dynamic_mode", g[4], 0.0, 0.0, Check::Kind::AtMost});
      metrics.add({"fragment_count_reported", double(st.fragment_particles), g[2], 0.0, Check::Kind::AbsDiff});
      metrics.add({"markers_on_fragments", g[7], 1.0, 0.0, Check::Kind::AtLeast});
      // Newton's second law for the fragments' centre of mass over the next windows.
      const Com c0 = fragment_com(m);
      const double t0 = m.time, span = vt.real("dynamic_window"), alpha = m.params.damping;
      const long nw = long(vt.integer("dynamic_windows"));
      for (long w = 1; w <= nw; ++w) qs.advance(t0 + double(w) * span);
      const Com c1 = fragment_com(m);
      const double t = m.time - t0;
      double err2 = 0.0, disp2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double a = c0.f[k] / (m.material.density * c0.n);  // Σ f_ext / (ρ N): m/s²
        const double dx = alpha > 0.0 ? a * t / alpha + (c0.v[k] - a / alpha) * (1.0 - std::exp(-alpha * t)) / alpha
                                      : c0.v[k] * t + 0.5 * a * t * t;
        const double got = c1.x[k] - c0.x[k];
        err2 += (got - dx) * (got - dx);
        disp2 += dx * dx;
      }
      metrics.add({"fragment_com_displacement_vs_newton", std::sqrt(err2 / disp2), vt.real("dynamic_tolerance"), 0.0,
                   Check::Kind::AtMost});
      metrics.add({"fragment_count_after_stepping", c1.n, c0.n, 0.0, Check::Kind::AbsDiff});
      metrics.add({"eroded_after_stepping", double(m.global_eroded_particles()), 0.0, 0.0, Check::Kind::AtMost});
      metrics.add({"body_residual_after_stepping", st.residual_last, m.params.qs.tolerance, 0.0, Check::Kind::AtMost});
      metrics.value("fragment_com_displacement_m", std::sqrt(disp2));
      metrics.value("fragment_steps_total", double(st.fragment_steps_total));
    }
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
