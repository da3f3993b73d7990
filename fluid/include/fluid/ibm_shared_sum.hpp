#pragma once
// Completes per-item partial sums whose contributions live on several ranks: the delta support
// of a marker (or a probe point) near a block side spans two or more blocks, each rank sums over
// the grid points it owns, and the shared items' partial sums are added across ranks. Items whose
// support lies on one rank need no communication. Set once per item set (collective; sizes the
// buffers), then reduce() any number of times without allocating.
#include <mpi.h>

#include <cstddef>
#include <span>
#include <vector>

namespace fsi::fluid {

class SharedSum {
 public:
  explicit SharedSum(MPI_Comm comm);

  // touches[i] != 0: this rank holds part of item i's support. Same item count on every rank;
  // `width` values per item. Collective.
  void set_items(std::span<const char> touches, int width);
  // values[i*width + w]: this rank's partial sum for item i. On return every item this rank
  // touches holds the total over all ranks (the others are left alone). Collective; no allocation.
  void reduce(std::span<double> values);

  std::size_t shared_count() const { return shared_.size(); }
  int ranks_touching(std::size_t item) const { return count_[item]; }

 private:
  MPI_Comm comm_;
  int size_ = 1;
  int width_ = 1;
  std::vector<char> touches_;         // this rank's part
  std::vector<int> count_;            // ranks touching each item
  std::vector<std::size_t> shared_;   // items touched by more than one rank (same on all ranks)
  std::vector<double> buffer_;
};

}  // namespace fsi::fluid
