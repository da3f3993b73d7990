// Pencil decomposition: block sizes, default axis order, Cartesian and sub-communicators.
#include "fluid/decomposition.hpp"

#include <cstdlib>
#include <string>

#include "fsi/error.hpp"

namespace fsi::fluid {

std::vector<int> block_sizes(int n, int p) {
  std::vector<int> sizes(std::size_t(p), n / p);
  for (int r = 0; r < n % p; ++r) ++sizes[std::size_t(r)];
  return sizes;
}

std::vector<int> block_offsets(int n, int p) {
  std::vector<int> sizes = block_sizes(n, p);
  std::vector<int> offsets(std::size_t(p), 0);
  for (int r = 1; r < p; ++r)
    offsets[std::size_t(r)] = offsets[std::size_t(r - 1)] + sizes[std::size_t(r - 1)];
  return offsets;
}

Int3 default_axis_order(const std::array<bool, 3>& periodic, const Int3& cells) {
  int tri = 1;
  if (periodic[1]) {
    if (!periodic[0])
      tri = 0;
    else if (!periodic[2])
      tri = 2;
  }
  // A single-cell axis (a 2D run) goes last: stages 0 and 1 never split it over P1.
  for (int a = 2; a >= 0; --a)
    if (cells[std::size_t(a)] == 1) tri = a;
  Int3 order{};
  int s = 0;
  for (int a = 0; a < 3; ++a)
    if (a != tri) order[std::size_t(s++)] = a;
  order[2] = tri;
  return order;
}

namespace {

const char* axis_name(int a) { return a == 0 ? "x" : (a == 1 ? "y" : "z"); }

}  // namespace

Decomposition::Decomposition(MPI_Comm comm, const Options& options)
    : cells_(options.cells), periodic_(options.periodic), order_(options.order) {
  if (order_[0] < 0) order_ = default_axis_order(periodic_, cells_);
  {
    std::array<bool, 3> seen{};
    for (int a : order_) {
      if (a < 0 || a > 2 || seen[std::size_t(a)])
        throw UserError("fluid decomposition: axis order must be a permutation of {0, 1, 2}");
      seen[std::size_t(a)] = true;
    }
  }
  int nranks = 0;
  MPI_Comm_size(comm, &nranks);
  int dims[2] = {options.dims[0], options.dims[1]};
  if ((dims[0] > 0 && dims[1] > 0 && dims[0] * dims[1] != nranks) || dims[0] < 0 || dims[1] < 0)
    throw UserError("fluid decomposition: dims " + std::to_string(dims[0]) + " x " +
                    std::to_string(dims[1]) + " do not multiply to the " + std::to_string(nranks) +
                    " ranks; set them so that P1*P2 = ranks, or 0 to choose automatically");
  // P1 splits order[0] and order[1], P2 splits order[1] and order[2] (in some stage each).
  auto fits = [&](int p1, int p2) {
    const auto n = [&](int s) { return cells_[std::size_t(order_[std::size_t(s)])]; };
    return n(0) >= p1 && n(1) >= p1 && n(1) >= p2 && n(2) >= p2;
  };
  if (dims[0] == 0 && dims[1] == 0) {
    // Most balanced factor pair that fits, the larger factor on P2: the 1 <-> 2 transpose
    // moves whole x rows and is the faster one (0.12 ms vs 0.26 ms per 128x64x64 transpose on
    // 2 ranks, 1 x 2 vs 2 x 1). Falls back to P1 > P2 when only that fits (2D runs).
    int best1 = 0;
    for (int p1 = 1; p1 <= nranks; ++p1) {
      if (nranks % p1 != 0) continue;
      const int p2 = nranks / p1;
      const bool better = best1 == 0 || (std::abs(p1 - p2) < std::abs(best1 - nranks / best1)) ||
                          (std::abs(p1 - p2) == std::abs(best1 - nranks / best1) && p1 < best1);
      if (fits(p1, p2) && better) best1 = p1;
    }
    if (best1 == 0) best1 = 1;  // nothing fits: reported below
    dims[0] = best1;
    dims[1] = nranks / best1;
  } else {
    MPI_Dims_create(nranks, 2, dims);
  }
  dims_ = {dims[0], dims[1]};
  // P1 splits order[1] (stage 0) and order[0] (stages 1, 2); P2 splits order[2] and order[1].
  auto need = [&](int axis, int p) {
    if (cells_[std::size_t(axis)] < p)
      throw UserError(std::string("fluid decomposition: ") +
                      std::to_string(cells_[std::size_t(axis)]) + " cells along " +
                      axis_name(axis) + " cannot be split over " + std::to_string(p) +
                      " ranks; use fewer ranks or another dims choice");
  };
  need(order_[0], dims_[0]);
  need(order_[1], dims_[0]);
  need(order_[1], dims_[1]);
  need(order_[2], dims_[1]);

  // Cart periodicity as seen by the home pencil's split axes (used by the halo exchange).
  int periods[2] = {periodic_[std::size_t(order_[1])] ? 1 : 0,
                    periodic_[std::size_t(order_[2])] ? 1 : 0};
  MPI_Cart_create(comm, 2, dims, periods, 0, &cart_);
  MPI_Comm_rank(cart_, &rank_);
  int c[2];
  MPI_Cart_coords(cart_, rank_, 2, c);
  coords_ = {c[0], c[1]};
  int keep_row[2] = {1, 0};  // vary along dim 0: ranks with the same coords[1]
  int keep_col[2] = {0, 1};
  MPI_Cart_sub(cart_, keep_row, &row_);
  MPI_Cart_sub(cart_, keep_col, &col_);
  for (int s = 0; s < 3; ++s) pencil_[std::size_t(s)] = pencil_of(s, coords_);
}

Decomposition::~Decomposition() {
  if (row_ != MPI_COMM_NULL) MPI_Comm_free(&row_);
  if (col_ != MPI_COMM_NULL) MPI_Comm_free(&col_);
  if (cart_ != MPI_COMM_NULL) MPI_Comm_free(&cart_);
}

int Decomposition::split_dim(int stage, int axis) const {
  // stage 0: order[1] -> P1, order[2] -> P2; stage 1: order[0] -> P1, order[2] -> P2;
  // stage 2: order[0] -> P1, order[1] -> P2.
  static constexpr int p1_slot[3] = {1, 0, 0};
  static constexpr int p2_slot[3] = {2, 2, 1};
  if (axis == order_[std::size_t(p1_slot[stage])]) return 0;
  if (axis == order_[std::size_t(p2_slot[stage])]) return 1;
  return -1;
}

Extent Decomposition::pencil_of(int stage, const std::array<int, 2>& coords) const {
  Extent e;
  for (int a = 0; a < 3; ++a) {
    const int d = split_dim(stage, a);
    const int n = cells_[std::size_t(a)];
    if (d < 0) {
      e.lo[std::size_t(a)] = 0;
      e.n[std::size_t(a)] = n;
    } else {
      const int p = dims_[std::size_t(d)];
      const int r = coords[std::size_t(d)];
      e.lo[std::size_t(a)] = block_offsets(n, p)[std::size_t(r)];
      e.n[std::size_t(a)] = block_sizes(n, p)[std::size_t(r)];
    }
  }
  return e;
}

}  // namespace fsi::fluid
