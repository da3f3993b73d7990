#pragma once
// 2D pencil decomposition of the global cell grid over a Px x Py Cartesian communicator
// (2DECOMP&FFT / CaNS style), generalised to any axis order.
//
// An axis order {a0, a1, a2} names the three pencil orientations the FFT solver walks through:
//   stage 0 ("home", where the fluid lives): a0 whole, a1 split over P1, a2 split over P2;
//   stage 1: a1 whole, a0 split over P1, a2 split over P2   (stage 0 <-> 1: row comm, size P1);
//   stage 2: a2 whole, a0 split over P1, a1 split over P2   (stage 1 <-> 2: column comm, size P2).
// The Poisson solver transforms along a0 and a1 and solves tridiagonal systems along a2; the
// default order puts a2 on a wall-bounded axis (y in a channel), e.g. {x, z, y}.
// Local arrays of every stage use the same memory order: x fastest, then y, then z.
// One rank (P1 = P2 = 1) runs the same code.
#include <mpi.h>

#include <array>
#include <cstddef>
#include <vector>

namespace fsi::fluid {

using Int3 = std::array<int, 3>;

// A rank's block of the global grid: first global cell index and cell count per axis.
struct Extent {
  Int3 lo{};
  Int3 n{};
  std::size_t size() const { return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]); }
};

// Block sizes of n cells over p parts: the first n % p parts get one extra cell.
std::vector<int> block_sizes(int n, int p);
std::vector<int> block_offsets(int n, int p);

// Default axis order for the FFT solver: the tridiagonal axis a2 is y if y is not periodic,
// else x, else z, else y (all periodic); a single-cell axis (2D run) is a2 instead, so any
// P1 x 1 layout works. a0 is the first remaining axis in x, y, z.
Int3 default_axis_order(const std::array<bool, 3>& periodic, const Int3& cells = {0, 0, 0});

class Decomposition {
 public:
  struct Options {
    Int3 cells{};                    // global cells per axis
    std::array<bool, 3> periodic{};  // per axis
    std::array<int, 2> dims{0, 0};   // P1, P2; {0, 0} = most balanced pair that fits, P1 <= P2
    Int3 order{-1, -1, -1};          // {-1,..} = default_axis_order(periodic)
  };

  // Collective over `comm`. Throws fsi::UserError if an axis would get fewer cells than ranks
  // or dims do not multiply to the communicator size.
  Decomposition(MPI_Comm comm, const Options& options);
  ~Decomposition();
  Decomposition(const Decomposition&) = delete;
  Decomposition& operator=(const Decomposition&) = delete;

  const Int3& cells() const { return cells_; }
  const std::array<bool, 3>& periodic() const { return periodic_; }
  const Int3& order() const { return order_; }
  const std::array<int, 2>& dims() const { return dims_; }
  const std::array<int, 2>& coords() const { return coords_; }
  int rank() const { return rank_; }
  int size() const { return dims_[0] * dims_[1]; }

  // This rank's block in stage s (0 = home, 1, 2) and any rank's (by cart coordinates).
  const Extent& pencil(int stage) const { return pencil_[stage]; }
  const Extent& home() const { return pencil_[0]; }
  Extent pencil_of(int stage, const std::array<int, 2>& coords) const;
  // Which cart dimension (0 = P1, 1 = P2) splits `axis` in stage s, -1 if the axis is whole.
  int split_dim(int stage, int axis) const;

  MPI_Comm cart() const { return cart_; }
  MPI_Comm row() const { return row_; }  // ranks sharing coords[1]: size P1 (stage 0 <-> 1)
  MPI_Comm col() const { return col_; }  // ranks sharing coords[0]: size P2 (stage 1 <-> 2)

 private:
  Int3 cells_{};
  std::array<bool, 3> periodic_{};
  Int3 order_{};
  std::array<int, 2> dims_{};
  std::array<int, 2> coords_{};
  int rank_ = 0;
  std::array<Extent, 3> pencil_{};
  MPI_Comm cart_ = MPI_COMM_NULL, row_ = MPI_COMM_NULL, col_ = MPI_COMM_NULL;
};

}  // namespace fsi::fluid
