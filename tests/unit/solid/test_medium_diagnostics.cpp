// Medium diagnostics (medium_diagnostics.hpp) and the G0 calibration (calibration.hpp):
// the box porosity at t = 0 equals the generator's achieved porosity exactly (aligned lattice),
// moving particles out of the box raises it by their volume, the distributed exceedance
// quantile is the exact order statistic, and the calibrated s0 of an affine stretch is the
// quantile of the independently computed bond stretches.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fsi/error.hpp"
#include "fsi/solid/calibration.hpp"
#include "fsi/solid/medium_diagnostics.hpp"
#include "fsi/solid/model.hpp"
#include "scene_helpers.hpp"

using namespace fsi::solid;

namespace {
const char* kPorous =
    "[solid]\nspacing = 0.001\n[[solid.shape]]\nkind = \"porous\"\nmin = [0.0, 0.0, 0.0]\n"
    "max = [0.02, 0.016, 0.012]\ndiameter = 0.005\nporosity = 0.65\nseed = 5\n";

fsi::config::Scene scene_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  auto scene = fsi::config::Scene::parse(text, "test.toml", overrides);
  scene.validate(solid_schema(), {"*"});
  return scene;
}
int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
}  // namespace

TEST(MediumDiagnostics, PorosityAtStartIsTheGeneratorsExactly) {
  for (const char* mode : {"solid-spheres", "void-spheres"}) {
    const auto scene = scene_of(kPorous, {std::string("solid.shape[0].mode=\"") + mode + "\""});
    const SolidParams params = params_from_scene(scene);
    const MediumBox box = medium_box(scene, params.geometry);
    ASSERT_TRUE(box.valid());
    EXPECT_DOUBLE_EQ(box.volume(), 0.02 * 0.016 * 0.012);
    SolidModel m(params, MPI_COMM_WORLD);
    const MediumMetrics mm = medium_metrics(m, box);
    const double achieved = params.geometry.ops.front().shape.porous->achieved_porosity();
    EXPECT_NEAR(mm.porosity, achieved, 1e-13) << mode;
    EXPECT_EQ(double(mm.particles_in_box), std::round((1.0 - achieved) * 20 * 16 * 12));
    EXPECT_EQ(mm.broken_bonds, 0);
    EXPECT_EQ(mm.mean_damage, 0.0);
    // Move the owned particles with x < 3 mm out of the box (−x): porosity rises by their volume.
    long long moved = 0;
    for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
      if (m.X0[i] < 0.003) {
        m.x[i] -= 0.01;
        ++moved;
      }
    long long all = 0;
    MPI_Allreduce(&moved, &all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_GT(all, 0);
    const MediumMetrics after = medium_metrics(m, box);
    EXPECT_NEAR(after.porosity - mm.porosity, double(all) * 1e-9 / box.volume(), 1e-13);
    // The removal hook: a dead particle leaves the box too.
    std::vector<std::uint8_t> alive(std::size_t(m.n_own), 1);
    long long dead = 0, dead_all = 0;
    for (std::size_t i = 0; i < alive.size(); ++i)
      if (m.X0[i] >= 0.003 && m.Y0[i] < 0.002) {
        alive[i] = 0;
        ++dead;
      }
    MPI_Allreduce(&dead, &dead_all, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    const MediumMetrics gone = medium_metrics(m, box, &alive);
    EXPECT_EQ(gone.particles_in_box, after.particles_in_box - dead_all);
  }
}

TEST(MediumDiagnostics, BoxFromSceneKeysAndTheirErrors) {
  const auto scene = scene_of(test::box_scene(4, 4, 4), {"solid.medium_min=[0.0, 0.0, 0.0]",
                                                         "solid.medium_max=[0.004, 0.002, 0.004]"});
  const SolidParams params = params_from_scene(scene);
  const MediumBox box = medium_box(scene, params.geometry);
  SolidModel m(params, MPI_COMM_WORLD);
  EXPECT_NEAR(medium_metrics(m, box).porosity, 0.0, 1e-14);  // 32 particles fill 4 x 2 x 4 mm
  EXPECT_FALSE(medium_box(scene_of(test::box_scene(2, 2, 2)), params.geometry).valid());  // no porous shape
  const auto half = scene_of(test::box_scene(2, 2, 2), {"solid.medium_min=[0.0, 0.0, 0.0]"});
  EXPECT_THROW(medium_box(half, params.geometry), fsi::UserError);
  const auto empty = scene_of(test::box_scene(2, 2, 2), {"solid.medium_min=[0.0, 0.0, 0.0]",
                                                         "solid.medium_max=[0.001, 0.0, 0.001]"});
  EXPECT_THROW(medium_box(empty, params.geometry), fsi::UserError);
}

TEST(Calibration, ExceedanceQuantileIsTheExactOrderStatistic) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<double> mine;
  for (int i = 1; i <= 1000; ++i)  // values (i − 500)/1e4 spread round-robin, shuffled order
    if ((i * 7919) % size == world_rank()) mine.push_back((((i * 7919) % 1000 + 1) - 500) * 1e-4);
  EXPECT_DOUBLE_EQ(exceedance_quantile(mine, 0.001, MPI_COMM_WORLD), 499e-4);  // 1 value above
  EXPECT_DOUBLE_EQ(exceedance_quantile(mine, 0.003, MPI_COMM_WORLD), 497e-4);  // 3 above
  EXPECT_DOUBLE_EQ(exceedance_quantile(mine, 0.0, MPI_COMM_WORLD), 500e-4);    // the maximum
  EXPECT_DOUBLE_EQ(exceedance_quantile(mine, 0.5, MPI_COMM_WORLD), 0.0);       // 500 above 0
  EXPECT_THROW(exceedance_quantile(mine, 1.0, MPI_COMM_WORLD), fsi::UserError);
  EXPECT_THROW(exceedance_quantile({}, 0.1, MPI_COMM_WORLD), fsi::UserError);
}

TEST(Calibration, AffineStretchGivesTheQuantileOfItsBondStretches) {
  SolidModel m(test::params_from_text(test::box_scene(6, 5, 4)), MPI_COMM_WORLD);
  // x' = X + a X e_x + b Y e_x (stretch plus shear): the stretch of bond ξ is
  // |(ξx (1 + a) + b ξy, ξy, ξz)|/|ξ| − 1, the same for every particle's bond of that offset.
  const double a = 2e-3, b = 1e-3;
  for (std::size_t i = 0; i < m.x.size(); ++i) m.x[i] = m.X0[i] * (1.0 + a) + b * m.Y0[i];
  std::vector<double> expect;  // every intact directed bond of every particle, from the stencil
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    for (auto e = std::size_t(m.bonds.row[i]); e < std::size_t(m.bonds.row[i + 1]); ++e) {
      const auto& n = m.stencil.offset[m.bonds.off[e]];
      const double h = m.params.spacing, xi[3] = {n[0] * h, n[1] * h, n[2] * h};
      const double L = std::sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
      const double z0 = xi[0] * (1.0 + a) + b * xi[1];
      expect.push_back(std::sqrt(z0 * z0 + xi[1] * xi[1] + xi[2] * xi[2]) / L - 1.0);
    }
  // Gather the sample on every rank (small) and take the order statistic by sorting.
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int n = int(expect.size());
  std::vector<int> counts(static_cast<std::size_t>(size), 0), displs(static_cast<std::size_t>(size), 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::partial_sum(counts.begin(), counts.end() - 1, displs.begin() + 1);
  std::vector<double> all(std::size_t(displs.back() + counts.back()));
  MPI_Allgatherv(expect.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  std::sort(all.begin(), all.end());
  for (const double p : {0.001, 0.003, 0.1}) {
    const auto k = std::size_t(std::floor(p * double(all.size())));
    const double s_ref = all[all.size() - 1 - k];
    const Calibration c = calibrate_critical_stretch(m, p);
    EXPECT_NEAR(c.s0, s_ref, 1e-13) << p;
    EXPECT_EQ(c.bonds, std::int64_t(all.size()));
    EXPECT_EQ(m.material.s0, c.s0);
    const double delta = m.material.horizon;
    EXPECT_NEAR(c.fracture_energy, 6.0 * 1e9 * delta * c.s0 * c.s0 / 5.0, 1e-12 * c.fracture_energy);
    // and G0 -> s0 through the material's own formula closes the loop
    const PmbMaterial back = PmbMaterial::make(3, false, 0.0, 1e9, c.fracture_energy, 0.0, delta, 2500.0);
    EXPECT_NEAR(back.s0, c.s0, 1e-12 * c.s0);
  }
}
