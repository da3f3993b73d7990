#pragma once
// Halo (ghost layer) exchange for arrays in the home pencil with `ghost` layers per side,
// memory order x fastest (fluid::Field layout: interior index 1..n, ghosts 0 and n+1 for
// ghost = 1). Cell-centred and face-centred arrays use the same routine: a face array stores
// the face on the high side of each cell (Field's convention), so both have n entries per axis
// and the same periodic wrap. Axes are exchanged one after the other (x, y, z), each including
// the ghosts of the previous ones, so edges and corners are filled too.
// Periodic axes wrap (to self when the axis is not split); non-periodic global boundaries are
// left alone (boundary conditions fill them). MPI datatypes are built once; exchange() does
// not allocate.
#include <mpi.h>

#include <array>

#include "fluid/decomposition.hpp"

namespace fsi::fluid {

class Halo {
 public:
  explicit Halo(const Decomposition& decomp, int ghost = 1);
  ~Halo();
  Halo(const Halo&) = delete;
  Halo& operator=(const Halo&) = delete;

  // `data` has (n[0]+2g)(n[1]+2g)(n[2]+2g) doubles, n = decomp.home().n.
  void exchange(double* data) const;
  // A fluid::Field (or any type with its interface); ghost must be 1.
  template <class FieldT>
  requires requires(FieldT& f) {
    f.stride_y();
    f.data();
  }
  void exchange(FieldT& field) const {
    check_shape(Int3{field.nx(), field.ny(), field.nz()});
    exchange(field.data());
  }

  int ghost() const { return ghost_; }

 private:
  void check_shape(const Int3& n) const;
  MPI_Comm cart_;
  int ghost_;
  Int3 n_{};
  // Per axis: neighbour ranks (low, high) in the cart, MPI_PROC_NULL at a wall.
  std::array<std::array<int, 2>, 3> neighbour_{};
  // Per axis: datatypes of the slabs sent to / received from the low and high side.
  std::array<std::array<MPI_Datatype, 2>, 3> send_{}, recv_{};
};

}  // namespace fsi::fluid
