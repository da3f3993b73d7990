// Halo exchange: one MPI_Sendrecv pair per axis with subarray datatypes built at set-up.
#include "fluid/halo.hpp"

#include "fsi/error.hpp"

namespace fsi::fluid {

namespace {

// A slab of `width` layers starting at `start` along `axis`, full extent in the other axes, of
// an array with ghosted extents `full` (x fastest).
MPI_Datatype slab_type(const Int3& full, int axis, int start, int width) {
  int sizes[3] = {full[0], full[1], full[2]};
  int sub[3] = {full[0], full[1], full[2]};
  int starts[3] = {0, 0, 0};
  sub[axis] = width;
  starts[axis] = start;
  MPI_Datatype t;
  MPI_Type_create_subarray(3, sizes, sub, starts, MPI_ORDER_FORTRAN, MPI_DOUBLE, &t);
  MPI_Type_commit(&t);
  return t;
}

}  // namespace

Halo::Halo(const Decomposition& decomp, int ghost)
    : cart_(decomp.cart()), ghost_(ghost), n_(decomp.home().n) {
  if (ghost_ < 1) throw UserError("fluid halo: ghost width must be at least 1");
  for (int a = 0; a < 3; ++a) {
    if (n_[std::size_t(a)] < ghost_)
      throw UserError("fluid halo: a block with fewer cells than ghost layers; use fewer ranks");
  }
  const Int3 full{n_[0] + 2 * ghost_, n_[1] + 2 * ghost_, n_[2] + 2 * ghost_};
  for (int a = 0; a < 3; ++a) {
    const int d = decomp.split_dim(0, a);
    int lo = MPI_PROC_NULL, hi = MPI_PROC_NULL;
    if (d >= 0) {
      MPI_Cart_shift(cart_, d, 1, &lo, &hi);
    } else if (decomp.periodic()[std::size_t(a)]) {
      lo = hi = decomp.rank();
    }
    neighbour_[std::size_t(a)] = {lo, hi};
    const int n = n_[std::size_t(a)];
    // send low: first interior layers; send high: last interior layers.
    send_[std::size_t(a)] = {slab_type(full, a, ghost_, ghost_), slab_type(full, a, n, ghost_)};
    // recv low: low ghosts; recv high: high ghosts.
    recv_[std::size_t(a)] = {slab_type(full, a, 0, ghost_), slab_type(full, a, n + ghost_, ghost_)};
  }
}

Halo::~Halo() {
  for (auto& side : send_)
    for (auto& t : side) MPI_Type_free(&t);
  for (auto& side : recv_)
    for (auto& t : side) MPI_Type_free(&t);
}

void Halo::exchange(double* data) const {
  constexpr int tag_up = 71, tag_down = 72;
  for (std::size_t a = 0; a < 3; ++a) {
    const auto [lo, hi] = neighbour_[a];
    // Upward: my high interior -> high neighbour's low ghosts.
    MPI_Sendrecv(data, 1, send_[a][1], hi, tag_up, data, 1, recv_[a][0], lo, tag_up, cart_,
                 MPI_STATUS_IGNORE);
    // Downward: my low interior -> low neighbour's high ghosts.
    MPI_Sendrecv(data, 1, send_[a][0], lo, tag_down, data, 1, recv_[a][1], hi, tag_down, cart_,
                 MPI_STATUS_IGNORE);
  }
}

void Halo::check_shape(const Int3& n) const {
  if (ghost_ != 1 || n != n_)
    throw UserError("fluid halo: field shape does not match the decomposition's home block");
}

}  // namespace fsi::fluid
