// XDMF 2 documents for HDF5 snapshots: per-snapshot files and a temporal collection.
#include "fsi/xdmf.hpp"

#include <charconv>
#include <stdexcept>

#include "fsi/output.hpp"

namespace fsi {

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Shortest decimal form that reads back to the same double.
std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string num(std::uint64_t v) { return std::to_string(v); }

std::string pad(int indent) { return std::string(static_cast<std::size_t>(indent), ' '); }

// Reference "file.h5:/path" with the .h5 file relative to the .xmf folder.
std::string h5_ref(const XdmfSnapshot& snap, const std::filesystem::path& xmf_dir,
                   const std::string& dataset) {
  std::filesystem::path rel;
  if (snap.h5_file.is_relative() == xmf_dir.is_relative() || xmf_dir.empty())
    rel = snap.h5_file.lexically_relative(xmf_dir);
  else
    rel = std::filesystem::absolute(snap.h5_file)
              .lexically_relative(std::filesystem::absolute(xmf_dir));
  if (rel.empty()) rel = snap.h5_file;
  const std::string path = dataset.starts_with('/') ? dataset : "/" + dataset;
  return xml_escape(rel.generic_string() + ":" + path);
}

std::string number_attrs(XdmfAttribute::Number n) {
  return n == XdmfAttribute::Number::Int64 ? R"(NumberType="Int" Precision="8")"
                                           : R"(NumberType="Float" Precision="8")";
}

std::string data_item(const std::string& dims, XdmfAttribute::Number n, const std::string& ref,
                      int indent) {
  return pad(indent) + "<DataItem Dimensions=\"" + dims + "\" " + number_attrs(n) +
         " Format=\"HDF\">" + ref + "</DataItem>\n";
}

// `dims`: the dimensions of one scalar dataset ("nz ny nx" or "N"); `center`: Cell or Node.
std::string attribute(const XdmfAttribute& a, const XdmfSnapshot& snap,
                      const std::filesystem::path& xmf_dir, const std::string& dims,
                      const std::string& center, int indent) {
  if (a.dataset.empty())
    throw std::invalid_argument("XDMF attribute '" + a.name + "' has no dataset");
  const bool vector = a.kind == XdmfAttribute::Kind::Vector;
  std::string s = pad(indent) + "<Attribute Name=\"" + xml_escape(a.name) + "\" AttributeType=\"" +
                  (vector ? "Vector" : "Scalar") + "\" Center=\"" + center + "\">\n";
  s += data_item(vector ? dims + " 3" : dims, a.number, h5_ref(snap, xmf_dir, a.dataset),
                 indent + 2);
  s += pad(indent) + "</Attribute>\n";
  return s;
}

// XDMF lists structured dimensions slowest first: "z y x".
std::string zyx(const std::array<std::uint64_t, 3>& v, std::uint64_t add) {
  return num(v[2] + add) + " " + num(v[1] + add) + " " + num(v[0] + add);
}

std::string grid_open(const std::string& name, const std::string& time, int indent) {
  return pad(indent) + "<Grid Name=\"" + xml_escape(name) + "\" GridType=\"Uniform\">\n" + time;
}

std::string cell_attributes(const std::vector<XdmfAttribute>& attrs, const XdmfSnapshot& snap,
                            const std::filesystem::path& xmf_dir,
                            const std::array<std::uint64_t, 3>& cells, int indent) {
  std::string s;
  for (const auto& a : attrs) s += attribute(a, snap, xmf_dir, zyx(cells, 0), "Cell", indent);
  return s;
}

std::string grid_xml(const XdmfCoRectGrid& g, const XdmfSnapshot& snap,
                     const std::filesystem::path& xmf_dir, const std::string& time, int indent) {
  const int i2 = indent + 2, i4 = indent + 4;
  std::string s = grid_open(g.name, time, indent);
  // Topology counts nodes (cells + 1); ORIGIN_DXDYDZ values are also in z y x order.
  s += pad(i2) + "<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" + zyx(g.cells, 1) +
       "\"/>\n";
  s += pad(i2) + "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
  s += pad(i4) + "<DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" " +
       "Format=\"XML\">" + num(g.origin[2]) + " " + num(g.origin[1]) + " " + num(g.origin[0]) +
       "</DataItem>\n";
  s += pad(i4) + "<DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" " +
       "Format=\"XML\">" + num(g.spacing[2]) + " " + num(g.spacing[1]) + " " + num(g.spacing[0]) +
       "</DataItem>\n";
  s += pad(i2) + "</Geometry>\n";
  s += cell_attributes(g.attributes, snap, xmf_dir, g.cells, i2);
  s += pad(indent) + "</Grid>\n";
  return s;
}

std::string grid_xml(const XdmfRectGrid& g, const XdmfSnapshot& snap,
                     const std::filesystem::path& xmf_dir, const std::string& time, int indent) {
  const int i2 = indent + 2, i4 = indent + 4;
  std::string s = grid_open(g.name, time, indent);
  s += pad(i2) + "<Topology TopologyType=\"3DRectMesh\" Dimensions=\"" + zyx(g.cells, 1) + "\"/>\n";
  s += pad(i2) + "<Geometry GeometryType=\"VXVYVZ\">\n";
  for (int d = 0; d < 3; ++d)
    s += data_item(num(g.cells[d] + 1), XdmfAttribute::Number::Float64,
                   h5_ref(snap, xmf_dir, g.node_datasets[d]), i4);
  s += pad(i2) + "</Geometry>\n";
  s += cell_attributes(g.attributes, snap, xmf_dir, g.cells, i2);
  s += pad(indent) + "</Grid>\n";
  return s;
}

std::string grid_xml(const XdmfPointSet& g, const XdmfSnapshot& snap,
                     const std::filesystem::path& xmf_dir, const std::string& time, int indent) {
  const int i2 = indent + 2, i4 = indent + 4;
  const std::string n = num(g.count);
  std::string s = grid_open(g.name, time, indent);
  s += pad(i2) + "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n +
       "\" NodesPerElement=\"1\"";
  if (g.connectivity_dataset.empty()) {
    s += "/>\n";
  } else {
    s += ">\n" + data_item(n, XdmfAttribute::Number::Int64,
                           h5_ref(snap, xmf_dir, g.connectivity_dataset), i4);
    s += pad(i2) + "</Topology>\n";
  }
  s += pad(i2) + "<Geometry GeometryType=\"XYZ\">\n";
  s += data_item(n + " 3", XdmfAttribute::Number::Float64,
                 h5_ref(snap, xmf_dir, g.positions_dataset), i4);
  s += pad(i2) + "</Geometry>\n";
  for (const auto& a : g.attributes) s += attribute(a, snap, xmf_dir, n, "Node", i2);
  s += pad(indent) + "</Grid>\n";
  return s;
}

constexpr const char* kHeader =
    "<?xml version=\"1.0\" ?>\n"
    "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"2.0\">\n"
    "  <Domain>\n";
constexpr const char* kFooter = "  </Domain>\n</Xdmf>\n";

}  // namespace

XdmfAttribute XdmfAttribute::scalar(std::string name, std::string dataset) {
  return {std::move(name), std::move(dataset), Kind::Scalar, Number::Float64};
}
XdmfAttribute XdmfAttribute::int_scalar(std::string name, std::string dataset) {
  return {std::move(name), std::move(dataset), Kind::Scalar, Number::Int64};
}
XdmfAttribute XdmfAttribute::vector(std::string name, std::string dataset) {
  return {std::move(name), std::move(dataset), Kind::Vector, Number::Float64};
}

std::string xdmf_snapshot_grid(const XdmfSnapshot& snap, const std::filesystem::path& xmf_dir,
                               int indent) {
  if (snap.grids.empty()) throw std::invalid_argument("XDMF snapshot without grids");
  const bool collection = snap.grids.size() > 1;
  const int inner = collection ? indent + 2 : indent;
  const std::string time = pad(inner + 2) + "<Time Value=\"" + num(snap.time) + "\"/>\n";
  std::string s;
  if (collection)
    s += pad(indent) + "<Grid Name=\"t=" + num(snap.time) +
         "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n" + pad(indent + 2) +
         "<Time Value=\"" + num(snap.time) + "\"/>\n";
  for (const auto& g : snap.grids)
    s += std::visit(
        [&](const auto& grid) {
          return grid_xml(grid, snap, xmf_dir, collection ? "" : time, inner);
        },
        g);
  if (collection) s += pad(indent) + "</Grid>\n";
  return s;
}

void write_xdmf_snapshot(const std::filesystem::path& xmf_path, const XdmfSnapshot& snap) {
  const std::string doc =
      std::string(kHeader) + xdmf_snapshot_grid(snap, xmf_path.parent_path(), 4) + kFooter;
  write_file_atomic(xmf_path, doc);
}

XdmfSeries::XdmfSeries(std::filesystem::path collection_path, bool per_snapshot_files)
    : path_(std::move(collection_path)), per_snapshot_files_(per_snapshot_files) {}

void XdmfSeries::add(XdmfSnapshot snap) {
  if (!snapshots_.empty() && snap.time < snapshots_.back().time)
    throw std::invalid_argument("XdmfSeries: snapshot times must not decrease");
  if (per_snapshot_files_) {
    std::filesystem::path xmf = snap.h5_file;
    xmf.replace_extension(".xmf");
    write_xdmf_snapshot(xmf, snap);
  }
  snapshots_.push_back(std::move(snap));
  const std::filesystem::path dir = path_.parent_path();
  std::string doc = kHeader;
  doc += "    <Grid Name=\"series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& s : snapshots_) doc += xdmf_snapshot_grid(s, dir, 6);
  doc += "    </Grid>\n";
  doc += kFooter;
  write_file_atomic(path_, doc);
}

}  // namespace fsi
