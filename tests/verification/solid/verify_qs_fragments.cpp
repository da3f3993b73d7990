// Quasi-static fragments (issue 8): a body cut free by breaking is detected (connectivity to
// the clamp over intact bonds), eroded and reported. Checks, with the scene's two blocks
// joined by a neck (configs/verification/solid_qs_fragments.toml):
//   - every particle of block B (x > neck end) is eroded and no particle of block A is;
//   - mass is accounted for: eroded + remaining particles = all particles, and the reported
//     eroded volume × ρ equals the mass of the eroded particles, to round-off;
//   - eroded particles send no markers, and the remaining body is in equilibrium (the last
//     solve converged; nothing is left to break).
#include <cmath>

#include "fsi/solid/markers.hpp"
#include "fsi/solid/quasi_static.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{"verify",
                              "fragments case",
                              {{"neck_min_x", config::Type::Real, "0.006", "m", "neck start"},
                               {"neck_max_x", config::Type::Real, "0.009", "m", "neck end"}}};
}  // namespace

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    Metrics metrics(c.scene_file);
    SolidModel m(params_from_scene(c.scene), MPI_COMM_WORLD);
    QuasiStatic qs(m);
    qs.advance(1e-3);
    const auto& st = qs.stats();
    const double neck0 = vt.real("neck_min_x"), neck1 = vt.real("neck_max_x");
    // Local counts: B particles not eroded, A particles eroded, eroded, remaining; eroded mass.
    double loc[6] = {0, 0, 0, 0, 0, 0}, g[6];
    const double particle_mass = m.material.density * m.volume;
    for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
      const bool eroded = m.motion[i] == Motion::Eroded;
      if (m.X0[i] > neck1 && !eroded) loc[0] += 1.0;
      if (m.X0[i] < neck0 && eroded) loc[1] += 1.0;
      (eroded ? loc[2] : loc[3]) += 1.0;
      if (eroded) loc[4] += particle_mass;
    }
    SurfaceMarkers mk;
    update_markers(m, mk);
    for (auto p : mk.particle) loc[5] += m.motion[std::size_t(p)] == Motion::Eroded ? 1.0 : 0.0;
    MPI_Allreduce(loc, g, 6, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    const double total = double(m.lattice.size());
    metrics.add({"block_b_not_eroded", g[0], 0.0, 0.0, Check::Kind::AtMost});
    metrics.add({"block_a_eroded", g[1], 0.0, 0.0, Check::Kind::AtMost});
    metrics.add({"particles_accounted", g[2] + g[3], total, 0.0, Check::Kind::AbsDiff});
    metrics.add({"eroded_count_reported", double(st.eroded_particles), g[2], 0.0, Check::Kind::AbsDiff});
    metrics.add({"eroded_mass_vs_reported_volume", g[4], st.eroded_volume * m.material.density, 1e-12});
    metrics.add({"markers_on_eroded_particles", g[5], 0.0, 0.0, Check::Kind::AtMost});
    metrics.add({"final_solve_residual", st.residual_last, m.params.qs.tolerance, 0.0, Check::Kind::AtMost});
    metrics.add({"break_cap_hits", double(st.break_cap_hits), 0.0, 0.0, Check::Kind::AtMost});
    metrics.value("eroded_particles", g[2]);
    metrics.value("eroded_volume_m3", st.eroded_volume);
    metrics.value("broken_bonds", double(m.global_broken_bonds()));
    metrics.value("break_rounds", double(st.break_rounds_last));
    metrics.value("bond_passes", double(st.passes_last));
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
