// Writes a small parallel output series (fluid grid + solid points, two snapshots) with XDMF,
// for the Python checks of tests/unit/io (io_xdmf_check, io_h5_summary). Fields are analytic so
// the checker can verify values against the geometry it reads from the .xmf:
//   grid cells:  p = x + 2 y + 3 z + t, velocity = (u, v, w) = (x, y, z) at cell centres;
//   points:      positions on a helix, r = |x|, id = 7 + global index.
// Usage: io_sample_writer OUTDIR   (under mpirun; OUTDIR must exist).
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fsi/h5_writer.hpp"
#include "fsi/xdmf.hpp"

namespace fs = std::filesystem;

namespace {

void write_step(const fs::path& dir, int step, double time, fsi::XdmfSeries* fluid_series,
                fsi::XdmfSeries* solid_series) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // Fluid: 6 x 5 x 4 cells, split in y, one ghost layer.
  fsi::GridBlock b;
  b.global = {6, 5, 4};
  b.local = b.global;
  b.ghost = {1, 1, 1};
  const std::uint64_t ny = b.global[1];
  b.local[1] = ny / size + (static_cast<std::uint64_t>(rank) < ny % size ? 1 : 0);
  for (int q = 0; q < rank; ++q)
    b.offset[1] += ny / size + (static_cast<std::uint64_t>(q) < ny % size ? 1 : 0);
  const std::array<double, 3> origin{-0.5, 0.0, 1.0}, spacing{0.25, 0.2, 0.5};
  const std::uint64_t mx = b.local[0] + 2, my = b.local[1] + 2, mz = b.local[2] + 2;
  std::vector<double> p(mx * my * mz, NAN), u(p.size(), NAN), v(p.size(), NAN), w(p.size(), NAN);
  for (std::uint64_t k = 0; k < b.local[2]; ++k)
    for (std::uint64_t j = 0; j < b.local[1]; ++j)
      for (std::uint64_t i = 0; i < b.local[0]; ++i) {
        const double x = origin[0] + (b.offset[0] + i + 0.5) * spacing[0];
        const double y = origin[1] + (b.offset[1] + j + 0.5) * spacing[1];
        const double z = origin[2] + (b.offset[2] + k + 0.5) * spacing[2];
        const std::size_t m = (i + 1) + mx * ((j + 1) + my * (k + 1));
        p[m] = x + 2 * y + 3 * z + time;
        u[m] = x;
        v[m] = y;
        w[m] = z;
      }
  char name[64];
  std::snprintf(name, sizeof name, "fluid_%06d.h5", step);
  const fs::path fluid_file = dir / name;
  {
    fsi::H5SnapshotWriter out(MPI_COMM_WORLD, fluid_file);
    out.set_attribute("time", time);
    out.set_attribute("step", std::int64_t{step});
    out.write_grid("p", b, p);
    out.write_grid("u", b, u);
    out.write_grid("v", b, v);
    out.write_grid("w", b, w);
    out.write_grid_vec3("velocity", b, u, v, w);
    out.close();
  }
  // Solid: 5 + 3 rank points on a helix.
  const std::uint64_t n_local = 5 + 3 * rank;
  const fsi::PointBlock pb = fsi::make_point_block(MPI_COMM_WORLD, n_local);
  std::vector<double> px(n_local), py(n_local), pz(n_local), r(n_local), vel(3 * n_local);
  std::vector<std::int64_t> id(n_local);
  for (std::uint64_t i = 0; i < n_local; ++i) {
    const double s = 0.3 * static_cast<double>(pb.offset + i) + time;
    px[i] = std::cos(s);
    py[i] = std::sin(s);
    pz[i] = 0.1 * s;
    r[i] = std::sqrt(px[i] * px[i] + py[i] * py[i] + pz[i] * pz[i]);
    vel[3 * i] = -py[i];
    vel[3 * i + 1] = px[i];
    vel[3 * i + 2] = 0.1;
    id[i] = 7 + static_cast<std::int64_t>(pb.offset + i);
  }
  std::snprintf(name, sizeof name, "solid_%06d.h5", step);
  const fs::path solid_file = dir / name;
  {
    fsi::H5SnapshotWriter out(MPI_COMM_WORLD, solid_file);
    out.set_attribute("time", time);
    out.set_attribute("step", std::int64_t{step});
    out.write_points_vec3("particles/x", pb, px, py, pz);
    out.write_points_vec3("particles/v", pb, vel);
    out.write_points("particles/r", pb, r);
    out.write_points("particles/id", pb, id);
    out.write_point_indices("particles/index", pb);
    out.close();
  }
  if (rank != 0) return;
  fsi::XdmfCoRectGrid grid{
      "fluid",
      b.global,
      origin,
      spacing,
      {fsi::XdmfAttribute::scalar("p", "p"), fsi::XdmfAttribute::vector("velocity", "velocity"),
       fsi::XdmfAttribute::scalar("u", "u")}};
  fluid_series->add({time, fluid_file, {grid}});
  fsi::XdmfPointSet pts{"solid",
                        pb.global,
                        "particles/x",
                        "particles/index",
                        {fsi::XdmfAttribute::vector("velocity", "particles/v"),
                         fsi::XdmfAttribute::scalar("r", "particles/r"),
                         fsi::XdmfAttribute::int_scalar("id", "particles/id")}};
  solid_series->add({time, solid_file, {pts}});
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  try {
    if (argc != 2) throw std::runtime_error("usage: io_sample_writer OUTDIR");
    const fs::path dir = argv[1];
    fsi::XdmfSeries fluid(dir / "fluid.xmf"), solid(dir / "solid.xmf");
    write_step(dir, 0, 0.0, &fluid, &solid);
    write_step(dir, 1, 0.25, &fluid, &solid);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "io_sample_writer: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);  // the other ranks may wait in a collective call
  }
  MPI_Finalize();
  return 0;
}
