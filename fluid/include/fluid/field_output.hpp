#pragma once
// Field snapshots for ParaView: DIR/fields/fluid_<step>.h5 (parallel HDF5: u, v, w interpolated
// to cell centres, p) and the temporal collection DIR/fluid.xmf (XDMF).
#include <mpi.h>

#include <filesystem>
#include <memory>

#include "fluid/grid.hpp"
#include "fluid/state.hpp"

namespace fsi {
class XdmfSeries;
}

namespace fsi::fluid {

class FieldOutput {
 public:
  FieldOutput(const Grid& grid, MPI_Comm comm, std::filesystem::path out_dir);
  ~FieldOutput();
  void write(const FluidState& s);  // collective

 private:
  Grid grid_;
  MPI_Comm comm_;
  int rank_ = 0;
  std::filesystem::path dir_;
  Field centred_;  // scratch for one interpolated component
  std::unique_ptr<XdmfSeries> series_;
};

}  // namespace fsi::fluid
