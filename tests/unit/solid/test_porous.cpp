// Random porous medium: reproducible from its seed, porosity within 0.01 of the target in both
// modes, the generator's porosity equal to an independent count of contains() on the lattice,
// and a solid built from it holding exactly (1 − porosity) of the box's lattice points.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include "fsi/error.hpp"
#include "fsi/solid/model.hpp"
#include "fsi/solid/porous_medium.hpp"
#include "scene_helpers.hpp"

using namespace fsi::solid;

namespace {
PorousSpec spec(PorousSpec::Mode mode, double porosity, std::uint64_t seed) {
  PorousSpec s;
  s.min = {0.0, 0.0, 0.0};
  s.max = {0.03, 0.02, 0.025};
  s.diameter = 0.006;
  s.porosity = porosity;
  s.seed = seed;
  s.mode = mode;
  s.spacing = 0.001;
  return s;
}

double counted_porosity(const PorousMedium& p) {
  const auto& s = p.spec();
  std::size_t total = 0, solid = 0;
  for (double z = s.min[2] + 0.5 * s.spacing; z < s.max[2]; z += s.spacing)
    for (double y = s.min[1] + 0.5 * s.spacing; y < s.max[1]; y += s.spacing)
      for (double x = s.min[0] + 0.5 * s.spacing; x < s.max[0]; x += s.spacing) {
        ++total;
        solid += p.contains({x, y, z}) ? 1 : 0;
      }
  return 1.0 - double(solid) / double(total);
}
}  // namespace

TEST(PorousMedium, ReproducibleAndOnTargetInBothModes) {
  for (auto mode : {PorousSpec::Mode::SolidSpheres, PorousSpec::Mode::VoidSpheres})
    for (double target : {0.55, 0.65, 0.8}) {
      const PorousMedium a(spec(mode, target, 7)), b(spec(mode, target, 7)), c(spec(mode, target, 8));
      EXPECT_NEAR(a.achieved_porosity(), target, 0.01);
      EXPECT_NEAR(counted_porosity(a), a.achieved_porosity(), 1e-12);
      ASSERT_EQ(a.sphere_count(), b.sphere_count());
      EXPECT_EQ(a.centres().front(), b.centres().front());
      EXPECT_EQ(a.centres().back(), b.centres().back());
      EXPECT_NE(a.centres().front(), c.centres().front());
    }
}

TEST(PorousMedium, RefusesATargetOneSphereOvershoots) {
  PorousSpec s = spec(PorousSpec::Mode::SolidSpheres, 0.9, 1);
  s.diameter = 0.03;  // one sphere fills most of the box
  EXPECT_THROW(PorousMedium{s}, fsi::UserError);
}

TEST(PorousMedium, SolidParticlesMatchThePorosity) {
  const std::string text =
      "[solid]\nspacing = 0.001\n[[solid.shape]]\nkind = \"porous\"\nmin = [0.0, 0.0, 0.0]\n"
      "max = [0.02, 0.02, 0.02]\ndiameter = 0.006\nporosity = 0.6\nseed = 3\n";
  const SolidParams params = test::params_from_text(text);
  const double achieved = params.geometry.ops.front().shape.porous->achieved_porosity();
  SolidModel m(params, MPI_COMM_WORLD);
  long long own = m.n_own, total = 0;
  MPI_Allreduce(&own, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(double(total), std::round((1.0 - achieved) * 8000.0));
  EXPECT_NEAR(achieved, 0.6, 0.01);
}
