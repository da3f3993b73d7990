#include "fluid/checkpoint.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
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
constexpr const char* kKind = "fsi-fluid checkpoint v1";

std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Owns an HDF5 handle; closes it on scope exit (error paths included).
template <herr_t (*Close)(hid_t)>
struct H5Handle {
  hid_t id;
  explicit H5Handle(hid_t i) : id(i) {}
  ~H5Handle() {
    if (id >= 0) Close(id);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
};

// Silences HDF5's error-stack printing while a checkpoint is read: a damaged file is reported
// in one line that names it, not in forty lines of library internals.
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// Values that are not finite in the interior of f (ghosts excluded), and the first one's cell.
long long count_not_finite(const Field& f, std::array<int, 3>& first) {
  long long bad = 0;
  for (int k = 1; k <= f.nz(); ++k)
    for (int j = 1; j <= f.ny(); ++j)
      for (int i = 1; i <= f.nx(); ++i)
        if (!std::isfinite(f(i, j, k)) && bad++ == 0) first = {i, j, k};
  return bad;
}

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

std::filesystem::path restore_newest_checkpoint(const std::filesystem::path& where, FluidState& s,
                                                const Grid& grid, MPI_Comm comm) {
  if (std::filesystem::is_regular_file(where)) {
    read_checkpoint(where, s, grid, comm);
    return where;
  }
  auto files = list_checkpoints(where / "checkpoints");
  if (files.empty()) files = list_checkpoints(where);
  if (files.empty()) find_checkpoint(where);  // throws the "no fluid checkpoint found" message
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string problems;
  for (auto it = files.rbegin(); it != files.rend(); ++it) {
    try {
      read_checkpoint(*it, s, grid, comm);
      return *it;
    } catch (const CheckpointSceneMismatch&) {
      throw;
    } catch (const UserError& e) {
      if (rank == 0) std::printf("fsi-fluid: --restart: skipping checkpoint %s\n", e.what());
      problems += std::string("\n  ") + e.what();
    }
  }
  throw UserError("--restart " + where.string() + ": no fluid checkpoint can be read:" + problems);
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
  w.set_attribute("kind", std::string(kKind));
  // the geometry it was written for: a restart with another grid or domain names the key
  w.set_attribute("length_x", grid.length[0]);
  w.set_attribute("length_y", grid.length[1]);
  w.set_attribute("length_z", grid.length[2]);
  const GridBlock b = block_of(grid);
  w.write_grid("u", b, s.vel.u.span());
  w.write_grid("v", b, s.vel.v.span());
  w.write_grid("w", b, s.vel.w.span());
  w.write_grid("p", b, s.p.span());
  w.close();
}

void read_checkpoint(const std::filesystem::path& file, FluidState& s, const Grid& grid,
                     MPI_Comm comm) {
  const std::string what = "fluid checkpoint '" + file.string() + "'";
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(file, ec);
  if (ec) throw UserError("cannot read " + what + ": " + ec.message());
  const QuietHdf5 quiet;
  // HDF5 ignores bytes past its end of allocation: data appended to the file means damage.
  // (H5Fget_eoa needs the POSIX driver, not MPI-IO: rank 0 asks and tells the others.)
  unsigned long long eoa = 0;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) {
    H5Handle<H5Fclose> posix(H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    haddr_t a = 0;
    if (posix.id >= 0 && H5Fget_eoa(posix.id, &a) >= 0 && a != HADDR_UNDEF) eoa = a;
  }
  MPI_Bcast(&eoa, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  H5Handle<H5Pclose> fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fapl_mpio(fapl.id, comm, MPI_INFO_NULL);
  H5Handle<H5Fclose> f(H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, fapl.id));
  if (f.id < 0) throw UserError("cannot open " + what + " as HDF5 (truncated or damaged)");
  if (eoa > 0 && std::uintmax_t(eoa) != bytes)
    throw UserError(what + " has " + std::to_string(bytes) + " bytes, its HDF5 structure ends at " +
                    std::to_string(eoa) + (bytes > eoa ? " (data appended: damaged)" : " (truncated)"));
  auto read_attr = [&](const char* name, hid_t type, void* out) {
    H5Handle<H5Aclose> a(H5Aopen(f.id, name, H5P_DEFAULT));
    if (a.id < 0 || H5Aread(a.id, type, out) < 0)
      throw UserError(what + " lacks a readable attribute '" + name + "' (not a fluid checkpoint, or damaged)");
  };
  std::int64_t step = 0;
  double time = 0.0, mean_dpdx = 0.0;
  read_attr("time", H5T_NATIVE_DOUBLE, &time);
  read_attr("step", H5T_NATIVE_INT64, &step);
  read_attr("mean_dpdx", H5T_NATIVE_DOUBLE, &mean_dpdx);
  if (!std::isfinite(time) || step < 0 || !std::isfinite(mean_dpdx))
    throw UserError(what + " has a damaged header (time " + text(time) + " s, step " + std::to_string(step) +
                    ", mean_dpdx " + text(mean_dpdx) + ")");
  const char* axes[3] = {"length_x", "length_y", "length_z"};
  for (int d = 0; d < 3; ++d) {
    if (H5Aexists(f.id, axes[d]) <= 0) continue;  // written before the geometry was recorded
    double length = 0.0;
    read_attr(axes[d], H5T_NATIVE_DOUBLE, &length);
    if (std::abs(length - grid.length[std::size_t(d)]) > 1e-12 * std::abs(grid.length[std::size_t(d)]))
      throw CheckpointSceneMismatch("fluid.length: " + what + " was written for a domain of " + text(length) + " m in " +
                      "xyz"[d] + ", the scene has " + text(grid.length[std::size_t(d)]) +
                      " m (restart with the scene that wrote it)");
  }
  Field* fields[4] = {&s.vel.u, &s.vel.v, &s.vel.w, &s.p};
  H5Handle<H5Pclose> dxpl(H5Pcreate(H5P_DATASET_XFER));
  H5Pset_dxpl_mpio(dxpl.id, H5FD_MPIO_COLLECTIVE);
  for (int q = 0; q < 4; ++q) {
    H5Handle<H5Dclose> ds(H5Dopen2(f.id, names[q], H5P_DEFAULT));
    if (ds.id < 0) throw UserError(what + " lacks dataset '" + names[q] + "' (not a fluid checkpoint, or damaged)");
    H5Handle<H5Sclose> fs(H5Dget_space(ds.id));
    hsize_t dims[3] = {0, 0, 0};
    if (H5Sget_simple_extent_ndims(fs.id) != 3 || H5Sget_simple_extent_dims(fs.id, dims, nullptr) < 0)
      throw UserError(what + ": dataset '" + names[q] + "' is not a 3D array (damaged)");
    if (dims[0] != hsize_t(grid.n_global[2]) || dims[1] != hsize_t(grid.n_global[1]) ||
        dims[2] != hsize_t(grid.n_global[0]))
      throw CheckpointSceneMismatch("fluid.grid: " + what + " has grid [" + std::to_string(dims[2]) + ", " +
                      std::to_string(dims[1]) + ", " + std::to_string(dims[0]) + "], the scene has [" +
                      std::to_string(grid.n_global[0]) + ", " + std::to_string(grid.n_global[1]) + ", " +
                      std::to_string(grid.n_global[2]) + "] (restart with the scene that wrote it)");
    const hsize_t start[3] = {hsize_t(grid.offset[2]), hsize_t(grid.offset[1]), hsize_t(grid.offset[0])};
    const hsize_t count[3] = {hsize_t(grid.n_local[2]), hsize_t(grid.n_local[1]), hsize_t(grid.n_local[0])};
    H5Sselect_hyperslab(fs.id, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const hsize_t mdims[3] = {count[0] + 2, count[1] + 2, count[2] + 2};
    H5Handle<H5Sclose> ms(H5Screate_simple(3, mdims, nullptr));
    const hsize_t mstart[3] = {1, 1, 1};
    H5Sselect_hyperslab(ms.id, H5S_SELECT_SET, mstart, nullptr, count, nullptr);
    int ok = H5Dread(ds.id, H5T_NATIVE_DOUBLE, ms.id, fs.id, dxpl.id, fields[q]->data()) >= 0 ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm);
    if (!ok) throw UserError("reading '" + std::string(names[q]) + "' from " + what + " failed (damaged)");
    // A NaN or Inf would only blow up later: refuse it here, naming the field and a cell.
    std::array<int, 3> cell{};
    long long bad = count_not_finite(*fields[q], cell);
    long long where[3] = {0, 0, 0};
    long long bad_all = 0;
    MPI_Allreduce(&bad, &bad_all, 1, MPI_LONG_LONG, MPI_SUM, comm);
    if (bad_all > 0) {
      // the lowest rank with a bad value names its first cell (global indices)
      int from = 0;
      int mine = bad > 0 ? rank : std::numeric_limits<int>::max();
      MPI_Allreduce(&mine, &from, 1, MPI_INT, MPI_MIN, comm);
      for (int d = 0; d < 3; ++d) where[d] = grid.offset[std::size_t(d)] + cell[std::size_t(d)] - 1;
      MPI_Bcast(where, 3, MPI_LONG_LONG, from, comm);
      throw UserError(what + ": " + std::to_string(bad_all) + " values of '" + names[q] +
                      "' are not finite (the first at cell [" + std::to_string(where[0]) + ", " +
                      std::to_string(where[1]) + ", " + std::to_string(where[2]) + "]; damaged, or written after a blow-up)");
    }
  }
  s.time = time;
  s.step = step;
  s.mean_dpdx = mean_dpdx;
}

}  // namespace fsi::fluid
