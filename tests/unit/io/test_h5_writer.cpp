// H5SnapshotWriter: every rank writes its block collectively, then every rank reads the whole
// file back serially and checks each value against the formula that generated it. Run on 1 and
// on 2 ranks (ctest io_unit_np1 / io_unit_np2), so the offsets and the collective paths with
// empty ranks are exercised.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/h5_writer.hpp"
#include "h5_read.hpp"

namespace fs = std::filesystem;
using fsi::GridBlock;
using fsi::H5SnapshotWriter;
using fsi::PointBlock;
using fsi::test::read_attribute;
using fsi::test::read_dataset;

namespace {

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int world_size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// A fresh directory shared by all ranks, per test and per world size.
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path("io_out_np" + std::to_string(world_size())) / info->name();
  if (world_rank() == 0) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return dir;
}

// Block split of n items over p parts: part r gets n/p, the first n%p parts one more.
std::uint64_t split_count(std::uint64_t n, int p, int r) {
  return n / p + (static_cast<std::uint64_t>(r) < n % p ? 1 : 0);
}
std::uint64_t split_offset(std::uint64_t n, int p, int r) {
  std::uint64_t o = 0;
  for (int q = 0; q < r; ++q) o += split_count(n, p, q);
  return o;
}

double grid_value(std::uint64_t i, std::uint64_t j, std::uint64_t k, double shift) {
  return shift + static_cast<double>(i) + 10.0 * static_cast<double>(j) +
         100.0 * static_cast<double>(k);
}

// This rank's array (x fastest, ghosts = sentinel) for a block split in direction `dir`.
std::vector<double> fill_block(const GridBlock& b, double shift) {
  const std::uint64_t mx = b.local[0] + 2 * b.ghost[0], my = b.local[1] + 2 * b.ghost[1],
                      mz = b.local[2] + 2 * b.ghost[2];
  std::vector<double> a(mx * my * mz, -999.0);
  for (std::uint64_t k = 0; k < b.local[2]; ++k)
    for (std::uint64_t j = 0; j < b.local[1]; ++j)
      for (std::uint64_t i = 0; i < b.local[0]; ++i)
        a[(i + b.ghost[0]) + mx * ((j + b.ghost[1]) + my * (k + b.ghost[2]))] =
            grid_value(b.offset[0] + i, b.offset[1] + j, b.offset[2] + k, shift);
  return a;
}

GridBlock split_block(std::array<std::uint64_t, 3> global, int dir,
                      std::array<std::uint64_t, 3> ghost) {
  GridBlock b;
  b.global = global;
  b.local = global;
  b.ghost = ghost;
  b.local[dir] = split_count(global[dir], world_size(), world_rank());
  b.offset[dir] = split_offset(global[dir], world_size(), world_rank());
  return b;
}

void expect_grid(const fs::path& file, const std::string& name, std::array<std::uint64_t, 3> global,
                 double shift) {
  const auto got = read_dataset<double>(file, name);
  ASSERT_EQ(got.dims.size(), 3u);
  EXPECT_EQ(got.dims[0], global[2]);  // stored z, y, x
  EXPECT_EQ(got.dims[1], global[1]);
  EXPECT_EQ(got.dims[2], global[0]);
  std::size_t n = 0;
  for (std::uint64_t k = 0; k < global[2]; ++k)
    for (std::uint64_t j = 0; j < global[1]; ++j)
      for (std::uint64_t i = 0; i < global[0]; ++i, ++n)
        ASSERT_EQ(got.values[n], grid_value(i, j, k, shift))
            << name << " at " << i << "," << j << "," << k;
}

}  // namespace

TEST(H5Writer, PointBlockOffsetsAreExclusivePrefixSums) {
  const int r = world_rank(), p = world_size();
  const PointBlock b = fsi::make_point_block(MPI_COMM_WORLD, 3 + 2 * r);
  std::uint64_t expect_offset = 0, expect_total = 0;
  for (int q = 0; q < p; ++q) {
    if (q < r) expect_offset += 3 + 2 * q;
    expect_total += 3 + 2 * q;
  }
  EXPECT_EQ(b.local, 3u + 2u * r);
  EXPECT_EQ(b.offset, expect_offset);
  EXPECT_EQ(b.global, expect_total);
}

TEST(H5Writer, GridHyperslabsWithGhostLayersRoundTrip) {
  const fs::path file = test_dir() / "grid.h5";
  const std::array<std::uint64_t, 3> gx{5, 4, 3}, gz{4, 3, 5}, gthin{2, 2, 1};
  const GridBlock bx = split_block(gx, 0, {1, 2, 0});        // split in x, uneven ghosts
  const GridBlock bz = split_block(gz, 2, {1, 1, 1});        // split in z
  const GridBlock bthin = split_block(gthin, 2, {0, 0, 0});  // rank 1 owns nothing at np=2
  const auto ax = fill_block(bx, 0.5), az = fill_block(bz, -7.25), athin = fill_block(bthin, 3);
  {
    H5SnapshotWriter w(MPI_COMM_WORLD, file);
    w.write_grid("p", bx, ax);
    w.write_grid("fluid/u", bz, az);  // intermediate group created
    w.write_grid("fluid/thin", bthin, athin);
    w.close();
  }
  expect_grid(file, "p", gx, 0.5);
  expect_grid(file, "fluid/u", gz, -7.25);
  expect_grid(file, "fluid/thin", gthin, 3);
}

TEST(H5Writer, GridRejectsWrongSizesAndBlocks) {
  const fs::path file = test_dir() / "bad.h5";
  H5SnapshotWriter w(MPI_COMM_WORLD, file);
  GridBlock b = split_block({4, 4, 4}, 0, {1, 1, 1});
  std::vector<double> too_small(b.memory_size() - 1);
  EXPECT_THROW(w.write_grid("p", b, too_small), std::invalid_argument);
  b.offset[1] = 1;  // offset + local > global in y
  std::vector<double> a(b.memory_size());
  EXPECT_THROW(w.write_grid("p", b, a), std::invalid_argument);
  w.close();
}

TEST(H5Writer, PointScalarsVectorsAndIdsRoundTrip) {
  const fs::path file = test_dir() / "points.h5";
  const int r = world_rank();
  // Rank 0 owns nothing on 2 ranks: the empty-selection path of the collective write.
  const std::uint64_t n_local = world_size() > 1 && r == 0 ? 0 : 4 + r;
  const PointBlock b = fsi::make_point_block(MPI_COMM_WORLD, n_local);
  std::vector<double> scalar(n_local), xyz(3 * n_local), x(n_local), y(n_local), z(n_local);
  std::vector<std::int64_t> ids(n_local);
  for (std::uint64_t i = 0; i < n_local; ++i) {
    const double g = static_cast<double>(b.offset + i);
    scalar[i] = 0.25 * g - 1.0;
    ids[i] = 1000 + static_cast<std::int64_t>(b.offset + i);
    for (int c = 0; c < 3; ++c) xyz[3 * i + c] = (c + 1) * g;
    x[i] = g + 0.1;
    y[i] = g + 0.2;
    z[i] = g + 0.3;
  }
  {
    H5SnapshotWriter w(MPI_COMM_WORLD, file);
    w.write_points("particles/damage", b, scalar);
    w.write_points("particles/id", b, ids);
    w.write_points_vec3("particles/x", b, xyz);
    w.write_points_vec3("particles/v", b, x, y, z);
    w.close();
  }
  const auto s = read_dataset<double>(file, "particles/damage");
  const auto id = read_dataset<std::int64_t>(file, "particles/id");
  const auto v1 = read_dataset<double>(file, "particles/x");
  const auto v2 = read_dataset<double>(file, "particles/v");
  ASSERT_EQ(s.dims, std::vector<hsize_t>{b.global});
  ASSERT_EQ(id.dims, std::vector<hsize_t>{b.global});
  ASSERT_EQ(v1.dims, (std::vector<hsize_t>{b.global, 3}));
  ASSERT_EQ(v2.dims, (std::vector<hsize_t>{b.global, 3}));
  const double soa_shift[3] = {0.1, 0.2, 0.3};
  for (std::uint64_t g = 0; g < b.global; ++g) {
    const double dg = static_cast<double>(g);
    EXPECT_EQ(s.values[g], 0.25 * dg - 1.0);
    EXPECT_EQ(id.values[g], 1000 + static_cast<std::int64_t>(g));
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(v1.values[3 * g + c], (c + 1) * dg);
      EXPECT_EQ(v2.values[3 * g + c], dg + soa_shift[c]);
    }
  }
}

TEST(H5Writer, AttributesAndReplicatedArrays) {
  const fs::path file = test_dir() / "attrs.h5";
  const std::vector<double> nodes{0.0, 0.1, 0.25, 0.5};
  {
    H5SnapshotWriter w(MPI_COMM_WORLD, file);
    w.set_attribute("time", 1.0);
    w.set_attribute("time", 0.125);  // replaced
    w.set_attribute("step", std::int64_t{42});
    w.set_attribute("program", std::string("fsi-fluid"));
    w.write_replicated("grid/x", nodes);
    w.close();
  }
  EXPECT_EQ(read_attribute<double>(file, "time"), 0.125);
  EXPECT_EQ(read_attribute<std::int64_t>(file, "step"), 42);
  EXPECT_EQ(fsi::test::read_string_attribute(file, "program"), "fsi-fluid");
  const auto x = read_dataset<double>(file, "grid/x");
  EXPECT_EQ(x.values, nodes);
}

TEST(H5Writer, FileAppearsOnlyAfterCloseAndUnclosedWriterLeavesOldFile) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "snap.h5";
  const fs::path tmp = dir / "snap.h5.tmp";
  const PointBlock b = fsi::make_point_block(MPI_COMM_WORLD, 2);
  const std::vector<double> first(2, 1.0), second(2, 2.0);
  {
    H5SnapshotWriter w(MPI_COMM_WORLD, file);
    w.write_points("a", b, first);
    EXPECT_TRUE(fs::exists(tmp));
    EXPECT_FALSE(fs::exists(file));
    w.close();
    EXPECT_TRUE(fs::exists(file));
    EXPECT_FALSE(fs::exists(tmp));
  }
  {
    // Overwrite attempt abandoned (as when an exception unwinds): the old snapshot survives.
    H5SnapshotWriter w(MPI_COMM_WORLD, file);
    w.write_points("a", b, second);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_FALSE(fs::exists(tmp));  // the abandoned temporary is removed
  const auto a = read_dataset<double>(file, "a");
  for (double v : a.values) EXPECT_EQ(v, 1.0);
}

TEST(H5Writer, MissingDirectoryIsAUserError) {
  const fs::path file = test_dir() / "no_such_dir" / "snap.h5";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // expected failure: keep the log quiet
  EXPECT_THROW(H5SnapshotWriter(MPI_COMM_WORLD, file), fsi::UserError);
  H5Eset_auto2(H5E_DEFAULT, reinterpret_cast<H5E_auto2_t>(H5Eprint2), stderr);
}

TEST(H5Writer, DuplicateDatasetIsAUserError) {
  const fs::path file = test_dir() / "dup.h5";
  H5SnapshotWriter w(MPI_COMM_WORLD, file);
  const PointBlock b = fsi::make_point_block(MPI_COMM_WORLD, 1);
  const std::vector<double> a{1.0};
  w.write_points("a", b, a);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  EXPECT_THROW(w.write_points("a", b, a), fsi::UserError);
  H5Eset_auto2(H5E_DEFAULT, reinterpret_cast<H5E_auto2_t>(H5Eprint2), stderr);
  w.close();
}

TEST(H5Writer, EmptyPointSetWritesZeroLengthDatasets) {
  const fs::path file = test_dir() / "empty.h5";
  const PointBlock b = fsi::make_point_block(MPI_COMM_WORLD, 0);
  ASSERT_EQ(b.global, 0u);
  {
    H5SnapshotWriter w(MPI_COMM_WORLD, file);
    w.write_points("markers/area", b, std::span<const double>{});
    w.write_points_vec3("markers/x", b, std::span<const double>{});
    w.close();
  }
  EXPECT_EQ(read_dataset<double>(file, "markers/area").dims, std::vector<hsize_t>{0});
  EXPECT_EQ(read_dataset<double>(file, "markers/x").dims, (std::vector<hsize_t>{0, 3}));
}

TEST(H5Writer, GridVectorsAndPointIndicesRoundTrip) {
  const fs::path file = test_dir() / "vec.h5";
  const std::array<std::uint64_t, 3> gdims{3, 4, 5};
  const GridBlock b = split_block(gdims, 1, {2, 1, 1});  // split in y
  const auto ax = fill_block(b, 0.0), ay = fill_block(b, 1000.0), az = fill_block(b, -1000.0);
  // More points than one index chunk (2048) on rank 1: different numbers of independent writes.
  const int r = world_rank();
  const PointBlock pb = fsi::make_point_block(MPI_COMM_WORLD, r == 0 ? 10 : 5000 + r);
  {
    H5SnapshotWriter w(MPI_COMM_WORLD, file);
    w.write_grid_vec3("velocity", b, ax, ay, az);
    w.write_point_indices("particles/index", pb);
    w.close();
  }
  const auto v = read_dataset<double>(file, "velocity");
  ASSERT_EQ(v.dims, (std::vector<hsize_t>{5, 4, 3, 3}));
  std::size_t n = 0;
  for (std::uint64_t k = 0; k < gdims[2]; ++k)
    for (std::uint64_t j = 0; j < gdims[1]; ++j)
      for (std::uint64_t i = 0; i < gdims[0]; ++i, n += 3) {
        ASSERT_EQ(v.values[n], grid_value(i, j, k, 0.0));
        ASSERT_EQ(v.values[n + 1], grid_value(i, j, k, 1000.0));
        ASSERT_EQ(v.values[n + 2], grid_value(i, j, k, -1000.0));
      }
  const auto idx = read_dataset<std::int64_t>(file, "particles/index");
  ASSERT_EQ(idx.dims, std::vector<hsize_t>{pb.global});
  for (std::uint64_t g = 0; g < pb.global; ++g)
    ASSERT_EQ(idx.values[g], static_cast<std::int64_t>(g));
}
