#include "fsi/solid/exchange.hpp"

#include <algorithm>

#include "fsi/error.hpp"

namespace fsi::solid {

IndexBlock IndexBlock::of_rank(std::int64_t n, int rank, int nranks) {
  const std::int64_t a = n * rank / nranks, b = n * (rank + 1) / nranks;
  return {a, b - a};
}

int IndexBlock::owner(std::int64_t gid, std::int64_t n, int nranks) {
  // Inverse of of_rank: the largest r with n r / P <= gid.
  int r = int((gid * nranks) / std::max<std::int64_t>(n, 1));
  while (r > 0 && n * r / nranks > gid) --r;
  while (r + 1 < nranks && n * (r + 1) / nranks <= gid) ++r;
  return r;
}

GhostExchange::GhostExchange(MPI_Comm comm, std::int32_t, std::span<const std::int64_t>,
                             std::vector<Peer> peers)
    : comm_(comm), peers_(std::move(peers)) {
  std::size_t ns = 0, nr = 0;
  for (const auto& p : peers_) {
    ns += p.send.size();
    nr += std::size_t(p.recv_count);
  }
  send_buf_.resize(kMaxComponents * ns);
  recv_buf_.resize(kMaxComponents * nr);
  requests_.resize(2 * peers_.size());
}

void GhostExchange::exchange(std::span<double* const> arrays) const {
  begin(arrays);
  finish(arrays);
}

void GhostExchange::begin(std::span<double* const> arrays) const {
  if (peers_.empty()) return;
  const std::size_t nc = arrays.size();
  FSI_ASSERT(nc <= kMaxComponents);
  std::size_t so = 0, ro = 0;
  int nreq = 0;
  for (const auto& p : peers_) {
    const std::size_t n = std::size_t(p.recv_count);
    MPI_Irecv(recv_buf_.data() + ro, int(nc * n), MPI_DOUBLE, p.rank, 71, comm_, &requests_[std::size_t(nreq++)]);
    ro += nc * n;
  }
  for (const auto& p : peers_) {
    double* buf = send_buf_.data() + so;
    const std::size_t n = p.send.size();
    for (std::size_t c = 0; c < nc; ++c) {
      const double* a = arrays[c];
      for (std::size_t k = 0; k < n; ++k) buf[c * n + k] = a[p.send[k]];
    }
    MPI_Isend(buf, int(nc * n), MPI_DOUBLE, p.rank, 71, comm_, &requests_[std::size_t(nreq++)]);
    so += nc * n;
  }
  pending_ = nreq;
}

void GhostExchange::finish(std::span<double* const> arrays) const {
  if (peers_.empty()) return;
  const std::size_t nc = arrays.size();
  MPI_Waitall(pending_, requests_.data(), MPI_STATUSES_IGNORE);
  pending_ = 0;
  std::size_t ro = 0;
  for (const auto& p : peers_) {
    const std::size_t n = std::size_t(p.recv_count);
    for (std::size_t c = 0; c < nc; ++c) {
      double* a = arrays[c] + p.recv_first;
      const double* buf = recv_buf_.data() + ro + c * n;
      std::copy(buf, buf + n, a);
    }
    ro += nc * n;
  }
}

}  // namespace fsi::solid
