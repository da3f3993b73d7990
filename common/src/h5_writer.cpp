// Parallel HDF5 snapshot writer: collective MPI-IO, atomic rename on rank 0 (see h5_writer.hpp).
#include "fsi/h5_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#include "fsi/error.hpp"
#include "fsi/output.hpp"

#ifndef H5_HAVE_PARALLEL
#error "poroFSI needs the MPI-enabled HDF5 (Debian: libhdf5-openmpi-dev)"
#endif

namespace fsi {

static_assert(std::is_same_v<hid_t, std::int64_t>, "HDF5 >= 1.10 expected (64-bit hid_t)");

namespace {

// Owns one HDF5 handle of a given kind; closes it on scope exit.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() {
    if (id_ >= 0) Close(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
};
using Space = Handle<H5Sclose>;
using Dataset = Handle<H5Dclose>;
using Attribute = Handle<H5Aclose>;
using Type = Handle<H5Tclose>;
using Plist = Handle<H5Pclose>;

// The message is built only on failure: the write path allocates nothing of its own.
void check_h5(herr_t status, const char* what, const std::filesystem::path& file,
              const std::string& name = {}) {
  if (status < 0)
    throw UserError("HDF5 failed to " + std::string(what) +
                    (name.empty() ? "" : " '" + name + "'") + " in " + file.string() +
                    " (see the HDF5 error stack above; is the disk full or the path wrong?)");
}

hid_t check_id(hid_t id, const char* what, const std::filesystem::path& file,
               const std::string& name = {}) {
  check_h5(id < 0 ? -1 : 0, what, file, name);
  return id;
}

// Creates dataset `name` of `rank` dims; throws UserError on failure (e.g. the name exists).
hid_t create_dataset(hid_t file, hid_t lcpl, const std::string& name, int rank, const hsize_t* dims,
                     hid_t type, const std::filesystem::path& path) {
  Space space(check_id(H5Screate_simple(rank, dims, nullptr), "create dataspace for", path, name));
  return check_id(H5Dcreate2(file, name.c_str(), type, space.get(), lcpl, H5P_DEFAULT, H5P_DEFAULT),
                  "create dataset (does it exist already?)", path, name);
}

// A hyperslab selection of a dataspace; an empty count selects nothing (ranks without data
// still take part in the collective write).
void select(hid_t space, const hsize_t* start, const hsize_t* stride, const hsize_t* count,
            int rank, const std::filesystem::path& path) {
  hsize_t n = 1;
  for (int d = 0; d < rank; ++d) n *= count[d];
  if (n == 0) {
    check_h5(H5Sselect_none(space), "select nothing", path);
  } else {
    check_h5(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, stride, count, nullptr),
             "select hyperslab", path);
  }
}

// Collective write of one selection: file selection (start, stride, count) of dataset `dset`,
// memory selection (mem_start, mem_count) of a buffer of dims mem_dims.
void write_selection(hid_t dset, hid_t dxpl, hid_t type, int file_rank, const hsize_t* start,
                     const hsize_t* stride, const hsize_t* count, int mem_rank,
                     const hsize_t* mem_dims, const hsize_t* mem_start, const hsize_t* mem_count,
                     const void* buffer, const std::string& name,
                     const std::filesystem::path& path) {
  Space file_space(check_id(H5Dget_space(dset), "get dataspace of", path, name));
  // A zero-length dataset has no storage to write to (HDF5 fails with an address overflow);
  // every rank sees the same global size, so all skip together.
  if (H5Sget_simple_extent_npoints(file_space.get()) == 0) return;
  select(file_space.get(), start, stride, count, file_rank, path);
  // HDF5 rejects zero-sized memory spaces and null buffers even for empty selections, so an
  // empty rank uses a one-element space with nothing selected and a dummy pointer.
  static constexpr double dummy = 0.0;
  const hsize_t one = 1;
  hsize_t n = 1;
  for (int d = 0; d < mem_rank; ++d) n *= mem_count[d];
  Space mem_space(check_id(
      n == 0 ? H5Screate_simple(1, &one, nullptr) : H5Screate_simple(mem_rank, mem_dims, nullptr),
      "create memory dataspace", path));
  if (n == 0) {
    check_h5(H5Sselect_none(mem_space.get()), "select nothing", path);
    buffer = &dummy;
  } else {
    select(mem_space.get(), mem_start, nullptr, mem_count, mem_rank, path);
  }
  check_h5(H5Dwrite(dset, type, mem_space.get(), file_space.get(), dxpl, buffer), "write dataset",
           path, name);
}

void write_attribute(hid_t file, const std::string& name, hid_t type, const void* value,
                     const std::filesystem::path& path) {
  if (H5Aexists(file, name.c_str()) > 0)
    check_h5(H5Adelete(file, name.c_str()), "replace attribute", path, name);
  Space space(check_id(H5Screate(H5S_SCALAR), "create attribute space", path));
  Attribute attr(
      check_id(H5Acreate2(file, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
               "create attribute", path, name));
  check_h5(H5Awrite(attr.get(), type, value), "write attribute", path, name);
}

void require_size(std::size_t have, std::uint64_t want, const std::string& name,
                  const char* part = "") {
  if (have != want)
    throw std::invalid_argument("H5SnapshotWriter: '" + name + part + "' got " +
                                std::to_string(have) + " values, expected " + std::to_string(want));
}

}  // namespace

std::uint64_t GridBlock::memory_size() const {
  std::uint64_t n = 1;
  for (int d = 0; d < 3; ++d) n *= local[d] + 2 * ghost[d];
  return n;
}

void GridBlock::check() const {
  for (int d = 0; d < 3; ++d) {
    if (offset[d] + local[d] > global[d])
      throw std::invalid_argument("GridBlock: offset + local exceeds global in direction " +
                                  std::to_string(d));
  }
}

PointBlock make_point_block(MPI_Comm comm, std::uint64_t n_local) {
  PointBlock block;
  block.local = n_local;
  std::uint64_t offset = 0;
  MPI_Exscan(&n_local, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  block.offset = rank == 0 ? 0 : offset;  // MPI_Exscan leaves rank 0's result undefined
  MPI_Allreduce(&n_local, &block.global, 1, MPI_UINT64_T, MPI_SUM, comm);
  return block;
}

H5SnapshotWriter::H5SnapshotWriter(MPI_Comm comm, std::filesystem::path path)
    : comm_(comm), path_(std::move(path)) {
  MPI_Comm_rank(comm_, &rank_);
  tmp_path_ = path_;
  tmp_path_ += ".tmp";
  Plist fapl(H5Pcreate(H5P_FILE_ACCESS));
  check_h5(H5Pset_fapl_mpio(fapl.get(), comm_, MPI_INFO_NULL), "set MPI-IO driver", path_);
  // Metadata reads and writes collective as well: fewer small independent I/O requests.
  H5Pset_all_coll_metadata_ops(fapl.get(), true);
  H5Pset_coll_metadata_write(fapl.get(), true);
  file_ = H5Fcreate(tmp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (file_ < 0)
    throw UserError("cannot create HDF5 file " + tmp_path_.string() +
                    ": does the output directory exist and is it writable?");
  dxpl_ = H5Pcreate(H5P_DATASET_XFER);
  dxpl_indep_ = H5Pcreate(H5P_DATASET_XFER);
  lcpl_ = H5Pcreate(H5P_LINK_CREATE);
  if (dxpl_ < 0 || dxpl_indep_ < 0 || lcpl_ < 0 ||
      H5Pset_dxpl_mpio(dxpl_, H5FD_MPIO_COLLECTIVE) < 0 ||
      H5Pset_dxpl_mpio(dxpl_indep_, H5FD_MPIO_INDEPENDENT) < 0 ||
      H5Pset_create_intermediate_group(lcpl_, 1) < 0) {
    release();
    throw UserError("cannot set up HDF5 property lists for " + tmp_path_.string());
  }
}

H5SnapshotWriter::~H5SnapshotWriter() {
  const bool unfinished = file_ >= 0;
  release();
  // error unwinding (a failed write, a full disk): no half-written temporary stays behind
  if (unfinished && rank_ == 0) remove_quietly(tmp_path_);
}

void H5SnapshotWriter::release() noexcept {
  if (lcpl_ >= 0) H5Pclose(lcpl_);
  if (dxpl_ >= 0) H5Pclose(dxpl_);
  if (dxpl_indep_ >= 0) H5Pclose(dxpl_indep_);
  if (file_ >= 0) H5Fclose(file_);
  lcpl_ = dxpl_ = dxpl_indep_ = file_ = -1;
}

void H5SnapshotWriter::set_attribute(const std::string& name, double value) {
  write_attribute(file_, name, H5T_NATIVE_DOUBLE, &value, path_);
}

void H5SnapshotWriter::set_attribute(const std::string& name, std::int64_t value) {
  write_attribute(file_, name, H5T_NATIVE_INT64, &value, path_);
}

void H5SnapshotWriter::set_attribute(const std::string& name, const std::string& value) {
  Type type(check_id(H5Tcopy(H5T_C_S1), "copy string type", path_));
  check_h5(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), "size string type", path_);
  check_h5(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "pad string type", path_);
  write_attribute(file_, name, type.get(), value.c_str(), path_);
}

void H5SnapshotWriter::write_grid(const std::string& name, const GridBlock& block,
                                  std::span<const double> data) {
  block.check();
  require_size(data.size(), block.memory_size(), name);
  // HDF5/XDMF order is (z, y, x); GridBlock is (x, y, z).
  const hsize_t dims[3] = {block.global[2], block.global[1], block.global[0]};
  const hsize_t start[3] = {block.offset[2], block.offset[1], block.offset[0]};
  const hsize_t count[3] = {block.local[2], block.local[1], block.local[0]};
  const hsize_t mem_dims[3] = {block.local[2] + 2 * block.ghost[2],
                               block.local[1] + 2 * block.ghost[1],
                               block.local[0] + 2 * block.ghost[0]};
  const hsize_t mem_start[3] = {block.ghost[2], block.ghost[1], block.ghost[0]};
  Dataset dset(create_dataset(file_, lcpl_, name, 3, dims, H5T_NATIVE_DOUBLE, path_));
  write_selection(dset.get(), dxpl_, H5T_NATIVE_DOUBLE, 3, start, nullptr, count, 3, mem_dims,
                  mem_start, count, data.data(), name, path_);
}

void H5SnapshotWriter::write_grid_vec3(const std::string& name, const GridBlock& block,
                                       std::span<const double> x, std::span<const double> y,
                                       std::span<const double> z) {
  block.check();
  require_size(x.size(), block.memory_size(), name, " (x)");
  require_size(y.size(), block.memory_size(), name, " (y)");
  require_size(z.size(), block.memory_size(), name, " (z)");
  const hsize_t dims[4] = {block.global[2], block.global[1], block.global[0], 3};
  const hsize_t count[4] = {block.local[2], block.local[1], block.local[0], 1};
  const hsize_t mem_dims[3] = {block.local[2] + 2 * block.ghost[2],
                               block.local[1] + 2 * block.ghost[1],
                               block.local[0] + 2 * block.ghost[0]};
  const hsize_t mem_start[3] = {block.ghost[2], block.ghost[1], block.ghost[0]};
  Dataset dset(create_dataset(file_, lcpl_, name, 4, dims, H5T_NATIVE_DOUBLE, path_));
  // One collective write per component: the file selection is component c of this block.
  const double* components[3] = {x.data(), y.data(), z.data()};
  for (hsize_t c = 0; c < 3; ++c) {
    const hsize_t start[4] = {block.offset[2], block.offset[1], block.offset[0], c};
    write_selection(dset.get(), dxpl_, H5T_NATIVE_DOUBLE, 4, start, nullptr, count, 3, mem_dims,
                    mem_start, count, components[c], name, path_);
  }
}

void H5SnapshotWriter::write_points(const std::string& name, const PointBlock& block,
                                    std::span<const double> data) {
  require_size(data.size(), block.local, name);
  const hsize_t dims = block.global, start = block.offset, count = block.local, zero = 0;
  Dataset dset(create_dataset(file_, lcpl_, name, 1, &dims, H5T_NATIVE_DOUBLE, path_));
  write_selection(dset.get(), dxpl_, H5T_NATIVE_DOUBLE, 1, &start, nullptr, &count, 1, &count,
                  &zero, &count, data.data(), name, path_);
}

void H5SnapshotWriter::write_points(const std::string& name, const PointBlock& block,
                                    std::span<const std::int64_t> data) {
  require_size(data.size(), block.local, name);
  const hsize_t dims = block.global, start = block.offset, count = block.local, zero = 0;
  Dataset dset(create_dataset(file_, lcpl_, name, 1, &dims, H5T_NATIVE_INT64, path_));
  write_selection(dset.get(), dxpl_, H5T_NATIVE_INT64, 1, &start, nullptr, &count, 1, &count, &zero,
                  &count, data.data(), name, path_);
}

void H5SnapshotWriter::write_points_vec3(const std::string& name, const PointBlock& block,
                                         std::span<const double> xyz) {
  require_size(xyz.size(), 3 * block.local, name);
  const hsize_t dims[2] = {block.global, 3};
  const hsize_t start[2] = {block.offset, 0};
  const hsize_t count[2] = {block.local, 3};
  const hsize_t zero[2] = {0, 0};
  Dataset dset(create_dataset(file_, lcpl_, name, 2, dims, H5T_NATIVE_DOUBLE, path_));
  write_selection(dset.get(), dxpl_, H5T_NATIVE_DOUBLE, 2, start, nullptr, count, 2, count, zero,
                  count, xyz.data(), name, path_);
}

void H5SnapshotWriter::write_points_vec3(const std::string& name, const PointBlock& block,
                                         std::span<const double> x, std::span<const double> y,
                                         std::span<const double> z) {
  require_size(x.size(), block.local, name, " (x)");
  require_size(y.size(), block.local, name, " (y)");
  require_size(z.size(), block.local, name, " (z)");
  const hsize_t dims[2] = {block.global, 3};
  const hsize_t count[2] = {block.local, 1};
  const hsize_t stride[2] = {1, 1};
  const hsize_t mem_count = block.local, zero = 0;
  Dataset dset(create_dataset(file_, lcpl_, name, 2, dims, H5T_NATIVE_DOUBLE, path_));
  // One collective write per column: the file selection is column c of this rank's rows.
  const double* columns[3] = {x.data(), y.data(), z.data()};
  for (hsize_t c = 0; c < 3; ++c) {
    const hsize_t start[2] = {block.offset, c};
    write_selection(dset.get(), dxpl_, H5T_NATIVE_DOUBLE, 2, start, stride, count, 1, &mem_count,
                    &zero, &mem_count, columns[c], name, path_);
  }
}

void H5SnapshotWriter::write_point_indices(const std::string& name, const PointBlock& block) {
  const hsize_t dims = block.global;
  Dataset dset(create_dataset(file_, lcpl_, name, 1, &dims, H5T_NATIVE_INT64, path_));
  if (block.global == 0) return;
  Space file_space(check_id(H5Dget_space(dset.get()), "get dataspace of", path_, name));
  constexpr hsize_t chunk = 2048;
  std::int64_t buffer[chunk];
  Space mem_space(
      check_id(H5Screate_simple(1, &chunk, nullptr), "create memory dataspace", path_, name));
  for (hsize_t done = 0; done < block.local; done += chunk) {
    const hsize_t n = std::min<hsize_t>(chunk, block.local - done);
    const hsize_t start = block.offset + done, zero = 0;
    for (hsize_t i = 0; i < n; ++i) buffer[i] = static_cast<std::int64_t>(start + i);
    select(file_space.get(), &start, nullptr, &n, 1, path_);
    select(mem_space.get(), &zero, nullptr, &n, 1, path_);
    check_h5(H5Dwrite(dset.get(), H5T_NATIVE_INT64, mem_space.get(), file_space.get(), dxpl_indep_,
                      buffer),
             "write dataset", path_, name);
  }
}

void H5SnapshotWriter::write_replicated(const std::string& name, std::span<const double> values) {
  const hsize_t dims = values.size(), zero = 0;
  const hsize_t count = rank_ == 0 ? values.size() : 0;
  Dataset dset(create_dataset(file_, lcpl_, name, 1, &dims, H5T_NATIVE_DOUBLE, path_));
  write_selection(dset.get(), dxpl_, H5T_NATIVE_DOUBLE, 1, &zero, nullptr, &count, 1, &dims, &zero,
                  &count, values.data(), name, path_);
}

void H5SnapshotWriter::close() {
  if (file_ < 0) throw std::logic_error("H5SnapshotWriter::close called twice");
  H5Pclose(lcpl_);
  H5Pclose(dxpl_);
  H5Pclose(dxpl_indep_);
  lcpl_ = dxpl_ = dxpl_indep_ = -1;
  const herr_t status = H5Fclose(file_);  // collective: flushes and closes on every rank
  file_ = -1;
  int ok = status >= 0 ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm_);
  if (!ok) {
    if (rank_ == 0) remove_quietly(tmp_path_);
    throw UserError("cannot write " + path_.string() + ": HDF5 failed to flush and close it (disk full?)");
  }
  std::string failure;
  if (rank_ == 0) {
    std::error_code ec;
    std::filesystem::rename(tmp_path_, path_, ec);
    if (ec) {
      ok = 0;
      failure = ec.message();
      remove_quietly(tmp_path_);
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm_);  // also a barrier: the final file exists after this
  if (!ok)
    throw UserError("cannot rename " + tmp_path_.string() + " to " + path_.string() +
                    (failure.empty() ? std::string() : ": " + failure));
}

}  // namespace fsi
