#pragma once
// The participant side of the runtime: what a solver needs to be coupled (docs/protocol.md).
// A poroFSI program does not write this loop: it implements fsi::CoupledSolver
// (coupled_solver.hpp) and fsi::serve (serve.hpp) runs it. The raw API, for other programs:
//
//   fsi::MpiSession mpi(argc, argv);
//   fsi::TransportOptions opt;  opt.name = "solid";  opt.apply_environment();  opt.apply_args(...)
//   auto p = fsi::Participant::bootstrap(opt);             // collective over MPI_COMM_WORLD
//   if (!p.coupled()) { run_alone(p.comm()); return 0; }   // standalone launch
//   for (;;) {
//     fsi::Command c = p.next_command();                   // collective, blocks without CPU
//     if (c.kind == fsi::CommandKind::Advance) {
//       if (c.advance.must_save()) save();  if (c.advance.must_restore()) restore();
//       p.receive_owned(my_ids, loads);                    // or receive(all) (replicated)
//       ... compute t0 -> t1 ...
//       p.done(report, my_part);                           // each rank its local points
//     } else if (c.kind == fsi::CommandKind::Stop) { p.done({}); break; } ...
//   }
//
// All calls are collective over comm(). Rank 0 talks to the coupler (ZeroMQ + MPI intercomm);
// the other ranks wait for rank 0's broadcast sleeping (MPI_Ibcast polled with growing sleeps,
// never a spinning MPI wait). A dead or silent coupler makes next_command() throw PeerFailure on
// every rank; the program should then call exit_without_finalize() (bootstrap.hpp).
#include <mpi.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "fsi/bootstrap.hpp"
#include "fsi/commands.hpp"
#include "fsi/interface_data.hpp"

namespace fsi {

class Participant {
 public:
  // Collective over MPI_COMM_WORLD. Throws UserError (bad options, rejected Hello) or
  // PeerFailure (no Welcome within registration_timeout_s).
  static Participant bootstrap(const TransportOptions& options);

  Participant(Participant&&) noexcept;
  Participant& operator=(Participant&&) noexcept;
  ~Participant();  // after a Stop: disconnects the data plane cleanly

  bool coupled() const;  // false in a standalone launch
  LaunchMode launch_mode() const;
  MPI_Comm comm() const;  // the program's own ranks
  int rank() const;
  int size() const;
  const CouplingInfo& coupling() const;  // from Welcome (empty when standalone)
  int participant_index() const;

  // Next command from the coupler (collective). Throws PeerFailure on every rank if the coupler
  // died, went silent for peer_timeout_s, or sent something invalid.
  Command next_command();

  // After an Advance (collective): the incoming arrays. receive(): every rank gets the whole
  // set (replicated). receive_owned(): each rank gets the entries for `owned_ids`, in that
  // order, and the number of them the partner sent; an id the partner did not send throws
  // UserError (MissingIds::Error) or is left at zero (MissingIds::Zero; received_positions()
  // says which). Call at most one of them once per Advance; done() discards data that were not
  // received. The by-id lookup is redone only when the incoming or the owned ids change.
  void receive(InterfaceData& out);
  std::size_t receive_owned(std::span<const std::int64_t> owned_ids, InterfaceData& out,
                            MissingIds missing = MissingIds::Error);
  // After receive_owned: per owned id, its position in the partner's set or -1 (not sent).
  std::span<const std::ptrdiff_t> received_positions() const;

  // Completes the current command (collective). After an Advance, `local_part` is this rank's
  // share of the outgoing set (fields must match Advance::send_fields, in that order); rank 0
  // gathers the parts in rank order and sends Done, then the arrays.
  void done(const DoneReport& report, const InterfaceData& local_part);
  void done(const DoneReport& report);  // Checkpoint / Restore / Stop (or Advance, no fields)

  // Reports a failure of the current command (collective) with Error; the program should then
  // exit non-zero. If only one rank failed, print and call MPI_Abort instead.
  void error(const std::string& message, ErrorKind kind = ErrorKind::Internal);

  struct Impl;

 private:
  explicit Participant(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsi
