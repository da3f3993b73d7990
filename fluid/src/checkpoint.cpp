#include "fluid/checkpoint.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/h5_writer.hpp"

namespace fsi::fluid {
namespace {

GridBlock block_of(const Grid& grid) {
  GridBlock b;
  for (int d = 0; d < 3; ++d) {
    b.global[d] = std::uint64_t(grid.n_global[d]);
    b.offset[d] = std::uint64_t(grid.offset[d]);
    b.local[d] = std::uint64_t(grid.n_local[d]);
    b.ghost[d] = 1;
  }
  return b;
}

const char* names[4] = {"u", "v", "w", "p"};

std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (name.rfind("fluid_", 0) == 0 && e.path().extension() == ".h5") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& out_dir, std::int64_t step) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "fluid_%010lld.h5", (long long)step);
  return out_dir / "checkpoints" / buf;
}

std::filesystem::path find_checkpoint(const std::filesystem::path& where) {
  if (std::filesystem::is_regular_file(where)) return where;
  for (const auto& dir : {where / "checkpoints", where}) {
    auto files = list_checkpoints(dir);
    if (!files.empty()) return files.back();
  }
  throw UserError("--restart " + where.string() +
                  ": no fluid checkpoint found (expected a fluid_*.h5 file or a run directory "
                  "with checkpoints/fluid_*.h5)");
}

void prune_checkpoints(const std::filesystem::path& out_dir, int keep) {
  auto files = list_checkpoints(out_dir / "checkpoints");
  for (std::size_t i = 0; i + std::size_t(keep) < files.size(); ++i) std::filesystem::remove(files[i]);
}

void write_checkpoint(const std::filesystem::path& file, const FluidState& s, const Grid& grid,
                      MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) std::filesystem::create_directories(file.parent_path());
  MPI_Barrier(comm);
  H5SnapshotWriter w(comm, file);
  w.set_attribute("time", s.time);
  w.set_attribute("step", std::int64_t(s.step));
  w.set_attribute("mean_dpdx", s.mean_dpdx);
  w.set_attribute("kind", std::string("fsi-fluid checkpoint v1"));
  const GridBlock b = block_of(grid);
  w.write_grid("u", b, s.vel.u.span());
  w.write_grid("v", b, s.vel.v.span());
  w.write_grid("w", b, s.vel.w.span());
  w.write_grid("p", b, s.p.span());
  w.close();
}

void read_checkpoint(const std::filesystem::path& file, FluidState& s, const Grid& grid,
                     MPI_Comm comm) {
  if (!std::filesystem::exists(file)) throw UserError("checkpoint " + file.string() + " does not exist");
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  const hid_t f = H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  if (f < 0) throw UserError("cannot open checkpoint " + file.string() + " as HDF5");
  auto read_attr = [&](const char* name, hid_t type, void* out) {
    const hid_t a = H5Aopen(f, name, H5P_DEFAULT);
    if (a < 0) {
      H5Fclose(f);
      throw UserError("checkpoint " + file.string() + " lacks attribute " + name);
    }
    H5Aread(a, type, out);
    H5Aclose(a);
  };
  std::int64_t step = 0;
  read_attr("time", H5T_NATIVE_DOUBLE, &s.time);
  read_attr("step", H5T_NATIVE_INT64, &step);
  read_attr("mean_dpdx", H5T_NATIVE_DOUBLE, &s.mean_dpdx);
  s.step = step;
  Field* fields[4] = {&s.vel.u, &s.vel.v, &s.vel.w, &s.p};
  const hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  for (int q = 0; q < 4; ++q) {
    const hid_t ds = H5Dopen2(f, names[q], H5P_DEFAULT);
    if (ds < 0) {
      H5Fclose(f);
      throw UserError("checkpoint " + file.string() + " lacks dataset " + names[q]);
    }
    const hid_t fs = H5Dget_space(ds);
    hsize_t dims[3];
    H5Sget_simple_extent_dims(fs, dims, nullptr);
    if (dims[0] != hsize_t(grid.n_global[2]) || dims[1] != hsize_t(grid.n_global[1]) ||
        dims[2] != hsize_t(grid.n_global[0])) {
      H5Dclose(ds);
      H5Fclose(f);
      throw UserError("checkpoint " + file.string() + " has grid " + std::to_string(dims[2]) + "x" +
                      std::to_string(dims[1]) + "x" + std::to_string(dims[0]) +
                      ", the scene has a different fluid.grid");
    }
    const hsize_t start[3] = {hsize_t(grid.offset[2]), hsize_t(grid.offset[1]), hsize_t(grid.offset[0])};
    const hsize_t count[3] = {hsize_t(grid.n_local[2]), hsize_t(grid.n_local[1]), hsize_t(grid.n_local[0])};
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const hsize_t mdims[3] = {count[0] + 2, count[1] + 2, count[2] + 2};
    const hid_t ms = H5Screate_simple(3, mdims, nullptr);
    const hsize_t mstart[3] = {1, 1, 1};
    H5Sselect_hyperslab(ms, H5S_SELECT_SET, mstart, nullptr, count, nullptr);
    const herr_t err = H5Dread(ds, H5T_NATIVE_DOUBLE, ms, fs, dxpl, fields[q]->data());
    H5Sclose(ms);
    H5Sclose(fs);
    H5Dclose(ds);
    if (err < 0) {
      H5Fclose(f);
      throw UserError("reading " + std::string(names[q]) + " from " + file.string() + " failed");
    }
  }
  H5Pclose(dxpl);
  H5Fclose(f);
}

}  // namespace fsi::fluid
