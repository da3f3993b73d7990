#pragma once
// Global transposes between neighbouring pencil stages (0 <-> 1 on the row communicator,
// 1 <-> 2 on the column communicator), as one MPI_Alltoallw with subarray datatypes built at
// set-up (no packing code, no allocation per call). Arrays have no ghosts, x fastest, the
// extents of Decomposition::pencil(stage).
// When the sub-communicator has one rank the two layouts are identical: trivial() is true and
// forward/backward are a copy (or nothing when src == dst).
#include <mpi.h>

#include <vector>

#include "fluid/decomposition.hpp"

namespace fsi::fluid {

class Transpose {
 public:
  // Between stage `from` and stage `from + 1` (from = 0 or 1).
  Transpose(const Decomposition& decomp, int from);
  ~Transpose();
  Transpose(const Transpose&) = delete;
  Transpose& operator=(const Transpose&) = delete;

  void forward(const double* src, double* dst) const;   // stage from -> from + 1
  void backward(const double* src, double* dst) const;  // stage from + 1 -> from
  bool trivial() const { return trivial_; }

 private:
  MPI_Comm comm_;
  bool trivial_;
  std::size_t count_a_, count_b_;              // local sizes in stage from, from + 1
  std::vector<MPI_Datatype> type_a_, type_b_;  // per peer: block in layout a / layout b
  std::vector<int> counts_, displs_;
};

}  // namespace fsi::fluid
