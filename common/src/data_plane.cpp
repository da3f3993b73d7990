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

void wait_sleeping(std::span<MPI_Request> requests) {
  auto sleep = std::chrono::microseconds(0);
  for (;;) {
    int done = 0;
    MPI_Testall(static_cast<int>(requests.size()), requests.data(), &done, MPI_STATUSES_IGNORE);
    if (done) return;
    if (sleep.count() > 0) std::this_thread::sleep_for(sleep);
    // The first ~50 tests spin (a reply in flight completes within microseconds), then sleep
    // grows geometrically to 1 ms.
    static constexpr auto kMaxSleep = std::chrono::microseconds(1000);
    sleep = sleep.count() == 0 ? std::chrono::microseconds(1)
                               : std::min(kMaxSleep, sleep + sleep / 4 + std::chrono::microseconds(1));
  }
}

void bcast_sleeping(void* buffer, int count, MPI_Datatype type, int root, MPI_Comm comm) {
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Ibcast(buffer, count, type, root, comm, &request);
  wait_sleeping(std::span<MPI_Request>(&request, 1));
}

void send(const InterfaceData& data, MPI_Comm comm, int dest, int tag_ids, int tag_values) {
  MPI_Send(data.ids().data(), mpi_count(data.size()), MPI_INT64_T, dest, tag_ids, comm);
  MPI_Send(data.values().data(), mpi_count(data.values().size()), MPI_DOUBLE, dest, tag_values,
           comm);
}

void isend(const InterfaceData& data, MPI_Comm comm, int dest, int tag_ids, int tag_values,
           MPI_Request requests[2]) {
  MPI_Isend(data.ids().data(), mpi_count(data.size()), MPI_INT64_T, dest, tag_ids, comm,
            &requests[0]);
  MPI_Isend(data.values().data(), mpi_count(data.values().size()), MPI_DOUBLE, dest, tag_values,
            comm, &requests[1]);
}

void recv(InterfaceData& data, MPI_Comm comm, int source, int tag_ids, int tag_values) {
  MPI_Request requests[2];
  MPI_Irecv(data.ids().data(), mpi_count(data.size()), MPI_INT64_T, source, tag_ids, comm,
            &requests[0]);
  MPI_Irecv(data.values().data(), mpi_count(data.values().size()), MPI_DOUBLE, source,
            tag_values, comm, &requests[1]);
  wait_sleeping(requests);
}

void bcast(InterfaceData& data, int root, MPI_Comm comm) {
  MPI_Bcast(data.ids().data(), mpi_count(data.size()), MPI_INT64_T, root, comm);
  MPI_Bcast(data.values().data(), mpi_count(data.values().size()), MPI_DOUBLE, root, comm);
}

}  // namespace fsi::data_plane
