// XDMF documents: the dimensions, orders (z y x), centring and h5 references ParaView relies on.
// (Well-formedness and the existence of every referenced dataset are checked by the Python
// test io_xdmf_check on the files written by io_sample_writer.)
#include <gtest/gtest.h>
#include <mpi.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fsi/xdmf.hpp"

namespace fs = std::filesystem;
using fsi::XdmfAttribute;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// XDMF functions do no MPI: each rank works in its own folder.
fs::path rank_dir() {
  int r = 0, p = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  MPI_Comm_size(MPI_COMM_WORLD, &p);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path("io_out_np" + std::to_string(p)) /
                       (std::string(info->name()) + "_rank" + std::to_string(r));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fsi::XdmfSnapshot fluid_snapshot(const fs::path& dir, double time) {
  fsi::XdmfCoRectGrid g;
  g.name = "fluid";
  g.cells = {8, 4, 2};
  g.origin = {0.0, -1.0, 0.5};
  g.spacing = {0.25, 0.5, 1.0};
  g.attributes = {XdmfAttribute::scalar("p", "p"), XdmfAttribute::vector("velocity", "velocity")};
  return {time, dir / "fluid_000001.h5", {g}};
}

}  // namespace

TEST(Xdmf, CoRectGridListsNodesAndCellsInZYXOrder) {
  const fs::path dir = rank_dir();
  const auto snap = fluid_snapshot(dir, 0.5);
  const std::string xml = fsi::xdmf_snapshot_grid(snap, dir, 0);
  // 8 x 4 x 2 cells -> 3 x 5 x 9 nodes listed z y x; attributes are per cell: 2 4 8.
  EXPECT_NE(xml.find(R"(TopologyType="3DCoRectMesh" Dimensions="3 5 9")"), std::string::npos);
  EXPECT_NE(xml.find(">0.5 -1 0</DataItem>"), std::string::npos) << xml;    // origin z y x
  EXPECT_NE(xml.find(">1 0.5 0.25</DataItem>"), std::string::npos) << xml;  // spacing z y x
  EXPECT_NE(
      xml.find(
          R"(Dimensions="2 4 8" NumberType="Float" Precision="8" Format="HDF">fluid_000001.h5:/p<)"),
      std::string::npos)
      << xml;
  EXPECT_NE(
      xml.find(
          R"(Dimensions="2 4 8 3" NumberType="Float" Precision="8" Format="HDF">fluid_000001.h5:/velocity<)"),
      std::string::npos)
      << xml;
  EXPECT_NE(xml.find(R"(Center="Cell")"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Time Value="0.5"/>)"), std::string::npos);
}

TEST(Xdmf, PointSetIsPolyvertexWithNodeAttributes) {
  const fs::path dir = rank_dir();
  fsi::XdmfPointSet pts;
  pts.name = "solid";
  pts.count = 17;
  pts.positions_dataset = "particles/x";
  pts.connectivity_dataset = "particles/index";
  pts.attributes = {XdmfAttribute::scalar("damage", "particles/damage"),
                    XdmfAttribute::int_scalar("id", "particles/id"),
                    XdmfAttribute::vector("velocity", "particles/v")};
  const fsi::XdmfSnapshot snap{2.0, dir / "sub" / "solid_000002.h5", {pts}};
  const std::string xml = fsi::xdmf_snapshot_grid(snap, dir, 0);
  EXPECT_NE(xml.find(R"(TopologyType="Polyvertex" NumberOfElements="17" NodesPerElement="1")"),
            std::string::npos);
  // h5 reference relative to the .xmf folder.
  EXPECT_NE(
      xml.find(
          R"(Dimensions="17 3" NumberType="Float" Precision="8" Format="HDF">sub/solid_000002.h5:/particles/x<)"),
      std::string::npos)
      << xml;
  EXPECT_NE(xml.find(R"(Dimensions="17" NumberType="Int" Precision="8")"), std::string::npos);
  EXPECT_NE(xml.find(R"(AttributeType="Vector" Center="Node")"), std::string::npos);
  EXPECT_NE(xml.find(R"(NodesPerElement="1">)"), std::string::npos);  // with connectivity
  EXPECT_NE(xml.find("sub/solid_000002.h5:/particles/index<"), std::string::npos);
}

TEST(Xdmf, SeriesRewritesCollectionAndWritesPerSnapshotFiles) {
  const fs::path dir = rank_dir();
  fsi::XdmfSeries series(dir / "fluid.xmf");
  series.add(fluid_snapshot(dir, 0.0));
  auto second = fluid_snapshot(dir, 0.1);
  second.h5_file = dir / "fluid_000002.h5";
  series.add(second);
  EXPECT_EQ(series.size(), 2u);
  const std::string coll = slurp(dir / "fluid.xmf");
  EXPECT_NE(coll.find(R"(CollectionType="Temporal")"), std::string::npos);
  EXPECT_NE(coll.find("fluid_000001.h5:/p"), std::string::npos);
  EXPECT_NE(coll.find("fluid_000002.h5:/p"), std::string::npos);
  EXPECT_NE(coll.find(R"(<Time Value="0.1"/>)"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "fluid_000001.xmf"));
  EXPECT_TRUE(fs::exists(dir / "fluid_000002.xmf"));
  EXPECT_THROW(series.add(fluid_snapshot(dir, 0.05)), std::invalid_argument);
}

TEST(Xdmf, SeveralGridsPerSnapshotFormASpatialCollection) {
  const fs::path dir = rank_dir();
  auto snap = fluid_snapshot(dir, 1.0);
  fsi::XdmfPointSet markers;
  markers.name = "markers";
  markers.count = 3;
  markers.positions_dataset = "markers/x";
  snap.grids.emplace_back(markers);
  const std::string xml = fsi::xdmf_snapshot_grid(snap, dir, 0);
  EXPECT_NE(xml.find(R"(CollectionType="Spatial")"), std::string::npos);
  EXPECT_EQ(xml.find("<Time"), xml.rfind("<Time"));  // one time for the whole collection
  EXPECT_NE(xml.find(R"(NodesPerElement="1"/>)"), std::string::npos);  // no connectivity
}

TEST(Xdmf, InvalidAttributesAreRejected) {
  const fs::path dir = rank_dir();
  auto snap = fluid_snapshot(dir, 0.0);
  std::get<fsi::XdmfCoRectGrid>(snap.grids[0])
      .attributes.push_back(XdmfAttribute::scalar("bad", ""));
  EXPECT_THROW(fsi::xdmf_snapshot_grid(snap, dir, 0), std::invalid_argument);
  EXPECT_THROW(fsi::xdmf_snapshot_grid(fsi::XdmfSnapshot{}, dir, 0), std::invalid_argument);
}
