// Pencil transposes with MPI_Alltoallw: for each peer the overlap of my block in one stage
// with the peer's block in the other stage, as subarray datatypes of the local arrays.
#include "fluid/transpose.hpp"

#include <algorithm>
#include <cstring>

namespace fsi::fluid {

namespace {

// Subarray of `local` (an Extent's array, x fastest) covering the global overlap with `other`.
MPI_Datatype overlap_type(const Extent& local, const Extent& other) {
  int sizes[3], sub[3], starts[3];
  for (int a = 0; a < 3; ++a) {
    const int lo = std::max(local.lo[std::size_t(a)], other.lo[std::size_t(a)]);
    const int hi = std::min(local.lo[std::size_t(a)] + local.n[std::size_t(a)],
                            other.lo[std::size_t(a)] + other.n[std::size_t(a)]);
    sizes[a] = local.n[std::size_t(a)];
    sub[a] = std::max(hi - lo, 0);
    starts[a] = lo - local.lo[std::size_t(a)];
  }
  MPI_Datatype t;
  if (sub[0] == 0 || sub[1] == 0 || sub[2] == 0) {
    MPI_Type_contiguous(0, MPI_DOUBLE, &t);
  } else {
    MPI_Type_create_subarray(3, sizes, sub, starts, MPI_ORDER_FORTRAN, MPI_DOUBLE, &t);
  }
  MPI_Type_commit(&t);
  return t;
}

}  // namespace

Transpose::Transpose(const Decomposition& decomp, int from)
    : comm_(from == 0 ? decomp.row() : decomp.col()),
      count_a_(decomp.pencil(from).size()),
      count_b_(decomp.pencil(from + 1).size()) {
  int p = 0;
  MPI_Comm_size(comm_, &p);
  trivial_ = (p == 1);
  const int dim = from == 0 ? 0 : 1;  // the cart dimension this sub-communicator spans
  const Extent& mine_a = decomp.pencil(from);
  const Extent& mine_b = decomp.pencil(from + 1);
  type_a_.resize(std::size_t(p));
  type_b_.resize(std::size_t(p));
  counts_.assign(std::size_t(p), 1);
  displs_.assign(std::size_t(p), 0);
  for (int r = 0; r < p; ++r) {
    std::array<int, 2> c = decomp.coords();
    c[std::size_t(dim)] = r;  // rank r of the sub-communicator has this coordinate
    const Extent peer_a = decomp.pencil_of(from, c);
    const Extent peer_b = decomp.pencil_of(from + 1, c);
    type_a_[std::size_t(r)] = overlap_type(mine_a, peer_b);  // what I hold in A that r needs in B
    type_b_[std::size_t(r)] = overlap_type(mine_b, peer_a);  // what I need in B that r holds in A
  }
}

Transpose::~Transpose() {
  for (auto& t : type_a_) MPI_Type_free(&t);
  for (auto& t : type_b_) MPI_Type_free(&t);
}

void Transpose::forward(const double* src, double* dst) const {
  if (trivial_) {
    if (src != dst) std::memcpy(dst, src, count_a_ * sizeof(double));
    return;
  }
  MPI_Alltoallw(src, counts_.data(), displs_.data(), type_a_.data(), dst, counts_.data(),
                displs_.data(), type_b_.data(), comm_);
}

void Transpose::backward(const double* src, double* dst) const {
  if (trivial_) {
    if (src != dst) std::memcpy(dst, src, count_b_ * sizeof(double));
    return;
  }
  MPI_Alltoallw(src, counts_.data(), displs_.data(), type_b_.data(), dst, counts_.data(),
                displs_.data(), type_a_.data(), comm_);
}

}  // namespace fsi::fluid
