#include "data_plane.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <thread>

#include "fsi/error.hpp"

namespace fsi::data_plane {

int mpi_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw UserError("interface exchange of " + std::to_string(n) +
                    " elements exceeds MPI's int count limit");
  return static_cast<int>(n);
}

void wait_sleeping(std::span<MPI_Request> requests, std::chrono::microseconds spin,
                   std::chrono::microseconds max_sleep) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  for (;;) {
    int done = 0;
    MPI_Testall(static_cast<int>(requests.size()), requests.data(), &done, MPI_STATUSES_IGNORE);
    if (done) return;
    const auto waited = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start);
    if (waited < spin) continue;
    std::this_thread::sleep_for(std::clamp(waited / 10, std::chrono::microseconds(20), max_sleep));
    // Two tests after each sleep: the first may only progress the transfer (a non-blocking
    // collective matches the arrived data on one call and completes on the next), and a
    // second sleep would double the latency of a rank that slept its longest.
    MPI_Testall(static_cast<int>(requests.size()), requests.data(), &done, MPI_STATUSES_IGNORE);
    if (done) return;
  }
}

void bcast_sleeping(void* buffer, int count, MPI_Datatype type, int root, MPI_Comm comm,
                    std::chrono::microseconds spin, std::chrono::microseconds max_sleep) {
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Ibcast(buffer, count, type, root, comm, &request);
  wait_sleeping(std::span<MPI_Request>(&request, 1), spin, max_sleep);
}

void isend(const InterfaceData& data, MPI_Comm comm, int dest, int tag_ids, int tag_values,
           MPI_Request requests[2]) {
  MPI_Isend(data.ids().data(), mpi_count(data.size()), MPI_INT64_T, dest, tag_ids, comm,
            &requests[0]);
  MPI_Isend(data.values().data(), mpi_count(data.values().size()), MPI_DOUBLE, dest, tag_values,
            comm, &requests[1]);
}

void send(const InterfaceData& data, MPI_Comm comm, int dest, int tag_ids, int tag_values) {
  MPI_Request requests[2];
  isend(data, comm, dest, tag_ids, tag_values, requests);
  wait_sleeping(requests);
}

void recv(InterfaceData& data, MPI_Comm comm, int source, int tag_ids, int tag_values) {
  MPI_Request requests[2];
  MPI_Irecv(data.ids().data(), mpi_count(data.size()), MPI_INT64_T, source, tag_ids, comm,
            &requests[0]);
  MPI_Irecv(data.values().data(), mpi_count(data.values().size()), MPI_DOUBLE, source, tag_values,
            comm, &requests[1]);
  wait_sleeping(requests);
}

void bcast(InterfaceData& data, int root, MPI_Comm comm) {
  MPI_Request requests[2];
  MPI_Ibcast(data.ids().data(), mpi_count(data.size()), MPI_INT64_T, root, comm, &requests[0]);
  MPI_Ibcast(data.values().data(), mpi_count(data.values().size()), MPI_DOUBLE, root, comm,
             &requests[1]);
  wait_sleeping(requests);
}

}  // namespace fsi::data_plane
