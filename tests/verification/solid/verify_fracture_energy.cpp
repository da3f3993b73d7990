// Fracture energy (issue 4): breaking every bond across a plane through a block. The block of
// n^3 particles is split at the lattice mid-plane x = n/2 Δ: the upper half is translated
// rigidly by Δ along x (every bond crossing the plane stretches far beyond s0, no other bond
// stretches), and one force pass breaks them. The solver's fracture-energy counter (energy at
// s0 of each broken bond, bond_kernel.hpp) per unit area is compared with the lattice sum
// computed here independently from the offsets: each offset n with n_x > 0 crosses the plane
// n_x (N − |n_y|)(N − |n_z|) times, each crossing costs c s0² |ξ| V² / 2. Exact to round-off,
// and the number of broken bonds equals the number of crossings exactly.
// Reported, not checked: the infinite-plane lattice sum G_lat = Σ_{n_x>0} n_x c s0² |ξ| V² / (2 Δ²)
// over G0 (the continuum integral that defines s0 gives G0 exactly; the discrete lattice at m = 3
// gives a fixed ratio below 1, a property of the discretisation, not a tolerance to meet).
#include <cmath>

#include "fsi/solid/bond_kernel.hpp"
#include "fsi/solid/diagnostics.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{"verify",
                              "fracture energy case",
                              {{"particles", config::Type::Int, "12", "", "block of N^3 particles"}}};
}

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    Metrics metrics(c.scene_file);
    SolidParams p = params_from_scene(c.scene);
    const int N = int(vt.integer("particles"));
    const double h = p.spacing;
    p.geometry.ops.clear();
    p.regions.clear();
    Shape box;
    box.max = {N * h, N * h, N * h};
    p.geometry.ops.push_back({box, false});
    p.breaking = true;
    SolidModel m(p, MPI_COMM_WORLD);
    const int cut = N / 2;
    for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
      if (m.lattice.index[std::size_t(m.gid[i])][0] >= cut) m.x[i] += h;
    m.exchange_positions();
    compute_bond_forces(m);
    const Energies e = energies(m);
    const double area = (N * h) * (N * h);
    const auto& s = m.stencil;
    const double V = m.volume, c0 = m.material.c, s0 = m.material.s0;
    double block_sum = 0.0, plane_sum = 0.0;
    std::int64_t crossings = 0;
    for (std::size_t o = 0; o < s.size(); ++o) {
      const auto& d = s.offset[o];
      if (d[0] <= 0) continue;
      const double bond = 0.5 * c0 * s0 * s0 * s.length[o] * s.weight[o] * V * V;
      const std::int64_t count = std::int64_t(d[0]) * (N - std::abs(d[1])) * (N - std::abs(d[2]));
      crossings += count;
      block_sum += double(count) * bond;
      plane_sum += double(d[0]) * bond / (h * h);
    }
    metrics.add({"fracture_energy_per_area_vs_lattice_sum", e.fracture / area, block_sum / area, 1e-12,
                 Check::Kind::RelDiff});
    metrics.add({"broken_bonds_equal_crossing_bonds", double(m.global_broken_bonds()), double(2 * crossings), 0.0,
                 Check::Kind::AbsDiff});
    metrics.value("G_lattice_over_G0", plane_sum / p.fracture_energy);
    metrics.value("block_G_over_G0", block_sum / area / p.fracture_energy);
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
