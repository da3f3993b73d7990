#pragma once
// Index decomposition along the space-filling curve: rank r owns the contiguous global ids
// [N r / P, N (r+1) / P). Ghosts are copies of off-rank bond partners, stored after the owned
// particles in global-id order, so the ghosts of one peer rank form one contiguous range. The
// send and receive lists are computed once (bonds are symmetric: what a peer needs from me is
// what I need from it) and reused every step with preallocated buffers.
#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

namespace fsi::solid {

struct IndexBlock {
  std::int64_t first = 0, count = 0;  // owned global ids [first, first + count)
  static IndexBlock of_rank(std::int64_t n_global, int rank, int nranks);
  static int owner(std::int64_t gid, std::int64_t n_global, int nranks);
};

class GhostExchange {
 public:
  struct Peer {
    int rank = 0;
    std::vector<std::int32_t> send;  // owned local indices, ascending global id
    std::int32_t recv_first = 0;     // first local ghost index of this peer's range
    std::int32_t recv_count = 0;
  };
  GhostExchange() = default;
  // ghost_gid: the ghosts' global ids (ascending), local index n_own + position;
  // send lists: for each peer, the owned local indices that have a partner owned by it.
  GhostExchange(MPI_Comm comm, std::int32_t n_own, std::span<const std::int64_t> ghost_gid,
                std::vector<Peer> peers);
  static constexpr std::size_t kMaxComponents = 6;
  // Copies owned values into the peers' ghost slots for up to kMaxComponents arrays of length n_local.
  void exchange(std::span<double* const> arrays) const;
  // The same in two halves, so work that needs no ghost can run in between (same arrays).
  void begin(std::span<double* const> arrays) const;
  void finish(std::span<double* const> arrays) const;
  const std::vector<Peer>& peers() const { return peers_; }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::vector<Peer> peers_;
  mutable std::vector<double> send_buf_, recv_buf_;
  mutable std::vector<MPI_Request> requests_;
  mutable int pending_ = 0;
};

}  // namespace fsi::solid
