#pragma once
// XDMF (version 2) descriptions of the HDF5 snapshots written by H5SnapshotWriter, so ParaView
// and VisIt open them ("Xdmf Reader" / "XDMF Reader (Xdmf3ReaderS)").
//
// - One .xmf per snapshot (write_xdmf_snapshot) and a temporal collection listing all snapshots
//   (XdmfSeries), each time step inlining its grids with references "file.h5:/dataset".
// - Structured fluid grids: 3DCoRectMesh (uniform spacing, origin + spacing inline) or
//   3DRectMesh (node coordinate arrays in the .h5, see H5SnapshotWriter::write_replicated).
//   Both carry cell-centred attributes (Center="Cell") of dims {nz, ny, nx}, as written by
//   H5SnapshotWriter::write_grid, or cell vectors {nz, ny, nx, 3} (write_grid_vec3).
//   Staggered (MAC) velocity components live on faces; the caller interpolates them to cell
//   centres (u_c = (u_{i-1/2} + u_{i+1/2})/2, etc.) and writes them either as scalar datasets
//   "u", "v", "w" next to "p", or as one vector "velocity" with write_grid_vec3 (ParaView then
//   shows glyphs/streamlines directly). XDMF JOIN functions are not used: ParaView's Xdmf3
//   reader ignores them.
// - Point sets (markers, peridynamic particles): Polyvertex topology, XYZ geometry from an
//   {N, 3} dataset, Node-centred attributes: {N} scalars or {N, 3} vectors. Give the point set
//   a connectivity dataset (H5SnapshotWriter::write_point_indices): without it ParaView's
//   legacy "XDMF Reader" shows the points but "Xdmf3 Reader" makes no vertex cells.
//
// Checked with ParaView 5.11 (Debian python3-paraview, XDMFReader and Xdmf3ReaderS) by
// tests/unit/io/check_paraview.py when it is installed.
//
// These functions do no MPI: call them on one rank (rank 0) after the .h5 file is closed.
// Files are written atomically (write_file_atomic).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace fsi {

struct XdmfAttribute {
  enum class Kind {
    Scalar,  // dataset {nz, ny, nx} (grids) / {N} (points)
    Vector   // dataset {nz, ny, nx, 3} / {N, 3}
  };
  enum class Number { Float64, Int64 };
  std::string name;     // name shown in ParaView
  std::string dataset;  // HDF5 dataset path inside the snapshot file
  Kind kind = Kind::Scalar;
  Number number = Number::Float64;

  static XdmfAttribute scalar(std::string name, std::string dataset);
  static XdmfAttribute int_scalar(std::string name, std::string dataset);
  static XdmfAttribute vector(std::string name, std::string dataset);
};

// Uniform grid of cells[0] x cells[1] x cells[2] cells (x, y, z), lower corner `origin` (m),
// cell size `spacing` (m).
struct XdmfCoRectGrid {
  std::string name;
  std::array<std::uint64_t, 3> cells{};
  std::array<double, 3> origin{};
  std::array<double, 3> spacing{};
  std::vector<XdmfAttribute> attributes;
};

// Non-uniform tensor grid: node coordinate datasets of cells[d] + 1 entries each (x, y, z).
struct XdmfRectGrid {
  std::string name;
  std::array<std::uint64_t, 3> cells{};
  std::array<std::string, 3> node_datasets;  // e.g. {"grid/x", "grid/y", "grid/z"}
  std::vector<XdmfAttribute> attributes;
};

// N points with positions in an {N, 3} dataset.
struct XdmfPointSet {
  std::string name;
  std::uint64_t count = 0;
  std::string positions_dataset;     // e.g. "particles/x"
  std::string connectivity_dataset;  // e.g. "particles/index"; empty: none (see above)
  std::vector<XdmfAttribute> attributes;
};

using XdmfGrid = std::variant<XdmfCoRectGrid, XdmfRectGrid, XdmfPointSet>;

// One snapshot: a time and the grids stored in one .h5 file.
struct XdmfSnapshot {
  double time = 0.0;  // s
  std::filesystem::path h5_file;
  std::vector<XdmfGrid> grids;
};

// The <Grid> element(s) of one snapshot, with h5 references relative to `xmf_dir` (the folder
// of the .xmf that will contain them). One grid is written as is, several as a spatial
// collection; either carries <Time Value=...>. Exposed for tests and for custom documents.
std::string xdmf_snapshot_grid(const XdmfSnapshot& snap, const std::filesystem::path& xmf_dir,
                               int indent);

// A complete XDMF document for one snapshot.
void write_xdmf_snapshot(const std::filesystem::path& xmf_path, const XdmfSnapshot& snap);

// Temporal collection file: add() appends a snapshot and rewrites the collection atomically, so
// the file is valid after every step (ParaView can open a running simulation's output). With
// `per_snapshot_files`, add() also writes "<h5 stem>.xmf" next to each .h5 file.
class XdmfSeries {
 public:
  explicit XdmfSeries(std::filesystem::path collection_path, bool per_snapshot_files = true);
  void add(XdmfSnapshot snap);
  std::size_t size() const { return snapshots_.size(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  bool per_snapshot_files_;
  std::vector<XdmfSnapshot> snapshots_;
};

}  // namespace fsi
