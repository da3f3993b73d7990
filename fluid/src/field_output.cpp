#include "fluid/field_output.hpp"

#include <cstdio>

#include "fsi/h5_writer.hpp"
#include "fsi/xdmf.hpp"

namespace fsi::fluid {

FieldOutput::FieldOutput(const Grid& grid, MPI_Comm comm, std::filesystem::path out_dir)
    : grid_(grid), comm_(comm), dir_(std::move(out_dir)),
      centred_(grid.n_local[0], grid.n_local[1], grid.n_local[2]) {
  MPI_Comm_rank(comm_, &rank_);
  if (rank_ == 0) {
    std::filesystem::create_directories(dir_ / "fields");
    series_ = std::make_unique<XdmfSeries>(dir_ / "fluid.xmf", false);
  }
  MPI_Barrier(comm_);
}

FieldOutput::~FieldOutput() = default;

void FieldOutput::write(const FluidState& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "fluid_%010lld.h5", (long long)s.step);
  const auto file = dir_ / "fields" / buf;
  GridBlock b;
  for (int d = 0; d < 3; ++d) {
    b.global[d] = std::uint64_t(grid_.n_global[d]);
    b.offset[d] = std::uint64_t(grid_.offset[d]);
    b.local[d] = std::uint64_t(grid_.n_local[d]);
    b.ghost[d] = 1;
  }
  H5SnapshotWriter w(comm_, file);
  w.set_attribute("time", s.time);
  w.set_attribute("step", std::int64_t(s.step));
  static const char* names[3] = {"u", "v", "w"};
  for (int c = 0; c < 3; ++c) {
    // Face → cell centre: mean of the two faces of the cell (ghost faces 0 valid).
    const Field& f = s.vel[c];
    const std::size_t stride = c == 0 ? 1 : (c == 1 ? f.stride_y() : f.stride_z());
    const double* a = f.data();
    double* o = centred_.data();
    for (int k = 1; k <= f.nz(); ++k)
      for (int j = 1; j <= f.ny(); ++j) {
        const std::size_t row = f.index(0, j, k);
        for (int i = 1; i <= f.nx(); ++i) o[row + i] = 0.5 * (a[row + i] + a[row + i - stride]);
      }
    w.write_grid(names[c], b, centred_.span());
  }
  w.write_grid("p", b, s.p.span());
  w.close();
  if (rank_ == 0) {
    XdmfCoRectGrid g;
    g.name = "fluid";
    for (int d = 0; d < 3; ++d) {
      g.cells[d] = std::uint64_t(grid_.n_global[d]);
      g.spacing[d] = grid_.spacing;
    }
    g.attributes = {XdmfAttribute::scalar("p", "p"), XdmfAttribute::scalar("u", "u"),
                    XdmfAttribute::scalar("v", "v"), XdmfAttribute::scalar("w", "w")};
    series_->add(XdmfSnapshot{s.time, file, {g}});
  }
}

}  // namespace fsi::fluid
