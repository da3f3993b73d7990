// solve() and Halo::exchange() allocate nothing through operator new (plans, buffers and MPI
// datatypes are made at set-up). Counts C++ allocations on this rank between two points.
#include <gtest/gtest.h>
#include <mpi.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "fluid/decomposition.hpp"
#include "fluid/halo.hpp"
#include "fluid/poisson.hpp"
#include "ghosted_block.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace fsi::fluid;

TEST(NoAllocation, SolveAndHaloAllocateNothing) {
  const long at_start = g_allocations.load();
  Decomposition::Options o;
  o.cells = {16, 12, 10};
  o.periodic = {true, false, true};
  Decomposition d(MPI_COMM_WORLD, o);
  PoissonSolver poisson(d, {AxisBc{}, AxisBc{Bc::Neumann, Bc::Neumann, Location::Cell}, AxisBc{}},
                        0.1, FFTW_ESTIMATE);
  PoissonSolver helmholtz(
      d, {AxisBc{}, AxisBc{Bc::Dirichlet, Bc::Dirichlet, Location::Face}, AxisBc{}}, 0.1,
      FFTW_ESTIMATE);
  Halo halo(d);
  EXPECT_GT(g_allocations.load(), at_start);  // the counter sees the set-up's allocations
  const Extent& e = d.home();
  test::Block f(e.n[0], e.n[1], e.n[2]);
  f.fill(0.25);
  poisson.solve_poisson(f);  // first call outside the count (lazy MPI set-up)
  halo.exchange(f);
  const long before = g_allocations.load();
  for (int s = 0; s < 3; ++s) {
    poisson.solve_poisson(f);
    helmholtz.solve_helmholtz(f, 0.01);
    halo.exchange(f);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}
