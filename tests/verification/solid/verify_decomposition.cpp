// Decomposition invariance (issue 4): the same scene on P ranks and on one rank (every rank
// also runs the whole scene on MPI_COMM_SELF as the reference) gives the same positions to
// 1e-12 relative and identical damage, with fracture and contact active. Two blocks collide
// (contact across the gap, across rank boundaries) and the reflected tension breaks bonds.
// Bond rows and contact lists are summed in global-id order on any decomposition, so the
// results are in fact bitwise equal; the tolerance is the issue's.
#include <algorithm>
#include <cmath>

#include "fsi/solid/integrator.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{"verify",
                              "decomposition case",
                              {{"steps", config::Type::Int, "300", "", "steps"},
                               {"speed", config::Type::Real, "1.0", "m/s", "impact speed of each block"},
                               {"split", config::Type::Real, "0.011", "m", "x between the two blocks"}}};

void launch(SolidModel& m, double speed, double split) {
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) m.vx[i] = m.X0[i] < split ? speed : -speed;
}
}  // namespace

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    int nranks = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &nranks);
    if (nranks < 2)  // on one rank the "parallel" run is the reference itself: nothing is checked
      throw UserError("the decomposition case compares a run on P >= 2 ranks with one on a single rank; "
                      "start it on 2 or more ranks (mpirun -np 2 ...)");
    Metrics metrics(c.scene_file);
    const SolidParams p = params_from_scene(c.scene);
    SolidModel par(p, MPI_COMM_WORLD), ser(p, MPI_COMM_SELF);
    launch(par, vt.real("speed"), vt.real("split"));
    launch(ser, vt.real("speed"), vt.real("split"));
    VelocityVerlet vp(par), vs(ser);
    const long steps = long(vt.integer("steps"));
    for (long s = 0; s < steps; ++s) {
      vp.step(par.dt);
      vs.step(ser.dt);
    }
    double scale = 0.0;
    for (double x : ser.X0) scale = std::max(scale, std::fabs(x));
    double loc[2] = {0.0, 0.0};
    for (std::size_t i = 0; i < std::size_t(par.n_own); ++i) {
      const auto g = std::size_t(par.gid[i]);
      const double d = std::max({std::fabs(par.x[i] - ser.x[g]), std::fabs(par.y[i] - ser.y[g]),
                                 std::fabs(par.z[i] - ser.z[g])});
      loc[0] = std::max(loc[0], d / scale);
      loc[1] = std::max(loc[1], std::fabs(par.damage[i] - ser.damage[g]));
    }
    double glob[2];
    MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    const double contacts = double(ser.contact.active);
    metrics.add({"position_difference_rel", glob[0], 1e-12, 0.0, Check::Kind::AtMost});
    metrics.add({"damage_difference", glob[1], 0.0, 0.0, Check::Kind::AtMost});
    metrics.add({"broken_bonds_equal", double(par.global_broken_bonds()), double(ser.broken_bonds), 0.0,
                 Check::Kind::AbsDiff});
    metrics.add({"fracture_active", double(ser.broken_bonds), 1.0, 0.0, Check::Kind::AtLeast});
    metrics.add({"contact_active_unbonded_pairs", contacts, 1.0, 0.0, Check::Kind::AtLeast});
    metrics.add({"ranks", double(nranks), 2.0, 0.0, Check::Kind::AtLeast});
    metrics.value("contact_builds", double(ser.contact.builds));
    metrics.value("contact_pair_pushes", contacts);
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
