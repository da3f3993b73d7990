// Notched plate under tension (issue 4): a 2D plane-stress plate with an edge notch on its
// mid-line is pulled apart by prescribed velocities on its top and bottom rows. Checks:
//  - initiation: the first bonds break within 2δ of the notch tip;
//  - growth: the crack (damage ≥ 0.3 within δ of the mid-line) runs beyond the tip;
//  - symmetry: the set-up is mirror-symmetric about the mid-line, so the damage of every
//    particle equals that of its mirror image (max difference ≤ tolerance).
#include <cmath>

#include "fsi/solid/integrator.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
using config::Type;
const config::Section kVerify{"verify",
                              "notched plate case",
                              {{"tip", Type::RealList, "[0.015, 0.025, 0.0]", "m", "notch tip"},
                               {"steps", Type::Int, "1500", "", "steps"},
                               {"symmetry_tolerance", Type::Real, "1e-6", "", "max |φ − φ_mirror|"}}};
}

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    Metrics metrics(c.scene_file);
    SolidModel m(params_from_scene(c.scene), MPI_COMM_WORLD);
    VelocityVerlet v(m);
    const auto tip = vt.reals("tip");
    const double delta = m.material.horizon;
    const auto N = m.lattice.size();
    std::vector<double> dmg(N);
    std::vector<int> counts(std::size_t(m.nranks)), displs(std::size_t(m.nranks));
    for (int r = 0; r < m.nranks; ++r) {
      const auto b = IndexBlock::of_rank(std::int64_t(N), r, m.nranks);
      counts[std::size_t(r)] = int(b.count);
      displs[std::size_t(r)] = int(b.first);
    }
    auto gather = [&] {
      MPI_Allgatherv(m.damage.data(), m.n_own, MPI_DOUBLE, dmg.data(), counts.data(), displs.data(), MPI_DOUBLE,
                     m.comm);
    };
    double init_dist = -1.0;
    long init_step = -1;
    const long steps = long(vt.integer("steps"));
    for (long s = 0; s < steps; ++s) {
      v.step(m.dt);
      if (init_step < 0 && m.global_broken_bonds() > 0) {
        gather();
        init_step = s;
        double far = 0.0;
        for (std::size_t g = 0; g < N; ++g)
          if (dmg[g] > 0.0)
            far = std::max(far, std::hypot(m.lattice.x[g] - tip[0], m.lattice.y[g] - tip[1]));
        init_dist = far;
      }
    }
    gather();
    // Crack length along the mid-line and mirror symmetry.
    const int ny = m.lattice.cells[1];
    double reach = tip[0], asym = 0.0, dsum = 0.0;
    for (std::size_t g = 0; g < N; ++g) {
      const auto& ix = m.lattice.index[g];
      if (dmg[g] >= 0.3 && std::fabs(m.lattice.y[g] - tip[1]) <= delta) reach = std::max(reach, m.lattice.x[g]);
      const std::int64_t mirror = m.lattice.at(ix[0], ny - 1 - ix[1], ix[2]);
      if (mirror >= 0) asym = std::max(asym, std::fabs(dmg[g] - dmg[std::size_t(mirror)]));
      dsum += dmg[g];
    }
    metrics.add({"initiation_distance_from_tip_m", init_dist < 0 ? 1.0 : init_dist, 2.0 * delta, 0.0,
                 Check::Kind::AtMost});
    metrics.add({"crack_growth_beyond_tip_m", reach - tip[0], 3.0 * m.params.spacing, 0.0, Check::Kind::AtLeast});
    metrics.add({"damage_mirror_asymmetry", asym, vt.real("symmetry_tolerance"), 0.0, Check::Kind::AtMost});
    metrics.value("initiation_step", double(init_step));
    metrics.value("broken_bonds", double(m.global_broken_bonds()));
    metrics.value("total_damage", dsum);
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
