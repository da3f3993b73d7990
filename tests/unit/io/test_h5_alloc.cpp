// The snapshot write calls allocate nothing on the C++ heap (HDF5 and MPI-IO use malloc for
// their own needs, which this test does not count). Counts operator new during the calls.
#include <gtest/gtest.h>
#include <mpi.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <vector>

#include "fsi/h5_writer.hpp"

namespace {
// Test-only counter: the replaced global operator new below must reach it.
std::atomic<long> g_news{0};
}  // namespace

void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEST(H5WriterAlloc, WriteCallsDoNotAllocate) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::filesystem::path dir = "io_out_np" + std::to_string(size);
  if (rank == 0) std::filesystem::create_directories(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  const fsi::PointBlock b = fsi::make_point_block(MPI_COMM_WORLD, 100);
  fsi::GridBlock g;
  g.global = {8, 6, 4 * static_cast<std::uint64_t>(size)};
  g.local = {8, 6, 4};
  g.offset = {0, 0, 4 * static_cast<std::uint64_t>(rank)};
  g.ghost = {1, 1, 1};
  const std::vector<double> x(100, 1.0), xyz(300, 2.0), cells(g.memory_size(), 3.0);
  const std::vector<std::int64_t> ids(100, 4);
  // Dataset names long enough to defeat the small-string optimisation if they were copied.
  const std::string n_grid = "fluid/pressure_at_cell_centres", n_s = "particles/damage_index",
                    n_id = "particles/identifiers", n_v = "particles/velocity_vectors",
                    n_soa = "particles/positions_from_components",
                    n_index = "particles/identifiers_index_rows";
  fsi::H5SnapshotWriter w(MPI_COMM_WORLD, dir / "alloc.h5");
  const long before = g_news.load();
  w.write_grid(n_grid, g, cells);
  w.write_points(n_s, b, x);
  w.write_points(n_id, b, ids);
  w.write_points_vec3(n_v, b, xyz);
  w.write_points_vec3(n_soa, b, x, x, x);
  w.write_point_indices(n_index, b);
  w.set_attribute("time", 1.5);
  const long during = g_news.load() - before;
  w.close();
  EXPECT_EQ(during, 0) << "operator new calls inside the write path";
}
