#pragma once
// The MPI side of an exchange (docs/protocol.md §4): a point set travels as two messages from
// one group leader to the other over their intercommunicator, ids (int64, N) then the
// field-major values (double, N * values_per_point), with fixed tags per direction.
#include <mpi.h>

#include <chrono>
#include <span>

#include "fsi/interface_data.hpp"

namespace fsi::data_plane {

inline constexpr int kTagToParticipantIds = 7101;
inline constexpr int kTagToParticipantValues = 7102;
inline constexpr int kTagToCouplerIds = 7201;
inline constexpr int kTagToCouplerValues = 7202;

// MPI int count of a buffer; throws UserError beyond 2^31-1 elements.
int mpi_count(std::size_t n);

// Waits for all requests with MPI_Testall: first spinning for `spin`, then sleeping between
// tests for a tenth of the time waited so far, capped at `max_sleep`, and testing twice after
// each sleep (a non-blocking collective may need one test to progress and one to complete).
// A rank waiting for a busy peer thus uses almost no CPU (never a spinning MPI_Wait) and adds at
// most ~10 % (or max_sleep) to the time it waited. Both sides of a transfer wait this way: on an
// oversubscribed machine a spinning peer steals the core the other side needs to progress a
// rendezvous (measured: 1e3-point window 4.0 ms with 2 ms spin vs 0.43 ms with 50 us,
// bench_runtime).
void wait_sleeping(std::span<MPI_Request> requests,
                   std::chrono::microseconds spin = std::chrono::microseconds(50),
                   std::chrono::microseconds max_sleep = std::chrono::microseconds(1000));
// MPI_Ibcast + wait_sleeping.
void bcast_sleeping(void* buffer, int count, MPI_Datatype type, int root, MPI_Comm comm,
                    std::chrono::microseconds spin, std::chrono::microseconds max_sleep);

// Send of ids and values to rank `dest` of `comm`, waiting with wait_sleeping.
void send(const InterfaceData& data, MPI_Comm comm, int dest, int tag_ids, int tag_values);
// Starts sends (two requests) of ids and values; `data` must stay untouched until completion.
void isend(const InterfaceData& data, MPI_Comm comm, int dest, int tag_ids, int tag_values,
           MPI_Request requests[2]);
// Receives into `data` (already shaped: fields and size set) and waits (sleeping).
void recv(InterfaceData& data, MPI_Comm comm, int source, int tag_ids, int tag_values);
// Broadcast of a shaped point set inside a group.
void bcast(InterfaceData& data, int root, MPI_Comm comm);

}  // namespace fsi::data_plane
