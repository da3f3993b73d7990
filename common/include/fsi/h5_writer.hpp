#pragma once
// Parallel HDF5 snapshot files (collective MPI-IO), written atomically.
//
// One H5SnapshotWriter = one file. Every rank of the communicator constructs it, calls the same
// write_* / set_attribute sequence with the same names (HDF5 metadata operations are collective),
// each passing only its own part of the data, then close(). The file is created as
// "<path>.tmp"; close() closes it on all ranks, waits for everyone, and rank 0 renames it to
// <path>, so a reader (ParaView, h5py, a restart) never sees a half-written snapshot.
//
// Layouts (see common/include/fsi/xdmf.hpp for the matching XDMF descriptions):
// - Structured grid: a global nx x ny x nz array of doubles, stored as an HDF5 dataset of dims
//   {nz, ny, nx} (C order, x fastest) — the order XDMF expects ("Z Y X"). Each rank passes its
//   block in x-fastest memory layout, optionally surrounded by ghost/halo layers that are skipped
//   through an HDF5 memory selection (no copy).
// - Points: N global points stored as {N} (scalars) or {N, 3} (vectors); rank r owns the
//   contiguous rows [offset_r, offset_r + n_r) with offset_r = MPI_Exscan of the local counts.
//   Vectors come either interleaved (x0 y0 z0 x1 ...) or as three SoA component arrays; the SoA
//   form writes the three columns through strided file selections (no copy).
//
// The write calls allocate nothing of their own; HDF5 and MPI-IO allocate what they need.
#include <mpi.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace fsi {

// This rank's block of a global structured (cell-centred) grid; indices are (x, y, z).
struct GridBlock {
  std::array<std::uint64_t, 3> global{};  // nx, ny, nz of the whole grid (cells)
  std::array<std::uint64_t, 3> offset{};  // global index of this block's first cell
  std::array<std::uint64_t, 3> local{};   // cells owned by this rank per direction
  // Ghost/halo layers around the owned block in the caller's array, per direction, on each
  // side. The memory array then has (local[d] + 2 ghost[d]) entries in direction d, x fastest.
  std::array<std::uint64_t, 3> ghost{};

  // Entries the caller's array must have: prod(local + 2 ghost).
  std::uint64_t memory_size() const;
  // Throws std::invalid_argument when offset + local exceeds global in some direction.
  void check() const;
};

// This rank's rows of a global point set (markers, particles).
struct PointBlock {
  std::uint64_t global = 0;  // N, points over all ranks
  std::uint64_t offset = 0;  // first global row owned by this rank
  std::uint64_t local = 0;   // rows owned by this rank
};

// Collective: offsets by MPI_Exscan and the total by MPI_Allreduce over `comm`.
PointBlock make_point_block(MPI_Comm comm, std::uint64_t n_local);

class H5SnapshotWriter {
 public:
  // Collective over `comm`. Creates "<path>.tmp" (truncating a stale one). Throws UserError
  // when the file cannot be created (e.g. the directory does not exist).
  H5SnapshotWriter(MPI_Comm comm, std::filesystem::path path);
  // Closes the HDF5 handles without renaming when close() was not called (error unwinding):
  // rank 0 removes the ".tmp" file and the final path is untouched.
  ~H5SnapshotWriter();
  H5SnapshotWriter(const H5SnapshotWriter&) = delete;
  H5SnapshotWriter& operator=(const H5SnapshotWriter&) = delete;

  // Attributes of the root group (e.g. "time" in s, "step"). Collective; every rank passes the
  // same value. Setting an existing name again replaces it.
  void set_attribute(const std::string& name, double value);
  void set_attribute(const std::string& name, std::int64_t value);
  void set_attribute(const std::string& name, const std::string& value);

  // Structured-grid scalar at dataset path `name` (e.g. "p" or "fluid/p"; intermediate groups
  // are created). `data` is this rank's array of block.memory_size() doubles, x fastest.
  void write_grid(const std::string& name, const GridBlock& block, std::span<const double> data);

  // Structured-grid 3-vector from three component arrays laid out like write_grid's: dataset
  // {nz, ny, nx, 3} (what XDMF Vector attributes expect), written column by column (no copy).
  void write_grid_vec3(const std::string& name, const GridBlock& block, std::span<const double> x,
                       std::span<const double> y, std::span<const double> z);

  // Point scalars: dataset {N}; data has block.local entries.
  void write_points(const std::string& name, const PointBlock& block, std::span<const double> data);
  void write_points(const std::string& name, const PointBlock& block,
                    std::span<const std::int64_t> data);
  // Point 3-vectors, interleaved: dataset {N, 3}; data has 3 * block.local entries.
  void write_points_vec3(const std::string& name, const PointBlock& block,
                         std::span<const double> xyz);
  // Point 3-vectors from SoA components: dataset {N, 3}; each span has block.local entries.
  void write_points_vec3(const std::string& name, const PointBlock& block,
                         std::span<const double> x, std::span<const double> y,
                         std::span<const double> z);

  // Global row indices 0..N-1 as int64 dataset {N}: the Polyvertex connectivity that the Xdmf3
  // reader of ParaView needs (XdmfPointSet::connectivity_dataset). Written in fixed-size chunks
  // from a stack buffer with independent I/O (no allocation).
  void write_point_indices(const std::string& name, const PointBlock& block);

  // A small array every rank holds in full (e.g. grid node coordinates for a rectilinear
  // XDMF grid): dataset {values.size()}, written by rank 0 only. Collective.
  void write_replicated(const std::string& name, std::span<const double> values);

  // Collective: closes the file on every rank, barrier, rank 0 renames "<path>.tmp" -> path,
  // then every rank learns the outcome (throws UserError on all ranks if the rename failed).
  // After close() returns, the final file exists for every rank.
  void close();

  const std::filesystem::path& path() const { return path_; }
  MPI_Comm comm() const { return comm_; }

 private:
  void release() noexcept;

  MPI_Comm comm_;
  int rank_ = 0;
  std::filesystem::path path_;
  std::filesystem::path tmp_path_;
  // HDF5 handles (hid_t is int64_t in HDF5 >= 1.10); kept as int64 so this header does not
  // pull in hdf5.h for every user.
  std::int64_t file_ = -1;
  std::int64_t dxpl_ = -1;        // collective transfer property list
  std::int64_t dxpl_indep_ = -1;  // independent transfer (ranks write different call counts)
  std::int64_t lcpl_ = -1;        // link creation: create intermediate groups
};

}  // namespace fsi
