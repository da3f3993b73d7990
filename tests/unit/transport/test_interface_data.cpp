// InterfaceData layout (field-major, interleaved components), resizing, by-id selection and
// the concatenation layout used to gather per-rank parts.
#include <gtest/gtest.h>

#include "fsi/error.hpp"
#include "fsi/interface_data.hpp"

namespace {

fsi::InterfaceData markers(std::size_t n) {
  fsi::InterfaceData d({{"x", 3}, {"area", 1}}, n);
  for (std::size_t i = 0; i < n; ++i) {
    d.ids()[i] = static_cast<std::int64_t>(100 + i);
    for (int c = 0; c < 3; ++c) d.field("x")[3 * i + c] = 10.0 * i + c;
    d.field("area")[i] = 0.5 * i;
  }
  return d;
}

TEST(InterfaceData, FieldMajorLayoutWithInterleavedComponents) {
  const auto d = markers(4);
  EXPECT_EQ(d.values_per_point(), 4);
  ASSERT_EQ(d.values().size(), 16u);
  EXPECT_EQ(d.field_offset(0), 0u);
  EXPECT_EQ(d.field_offset(1), 12u);
  // Point 2, component y of x, then the area block after all x values.
  EXPECT_EQ(d.values()[3 * 2 + 1], 21.0);
  EXPECT_EQ(d.values()[12 + 3], 1.5);
}

TEST(InterfaceData, ResizeKeepsLeadingPointsAndZeroesNewOnes) {
  auto d = markers(4);
  d.resize(6);
  EXPECT_EQ(d.size(), 6u);
  EXPECT_EQ(d.field("x")[3 * 3 + 2], 32.0);
  EXPECT_EQ(d.field("area")[3], 1.5);
  EXPECT_EQ(d.field("area")[5], 0.0);
  EXPECT_EQ(d.ids()[3], 103);
  d.resize(2);
  EXPECT_EQ(d.field("x")[3 * 1], 10.0);
  EXPECT_EQ(d.field("area")[1], 0.5);
  EXPECT_EQ(d.values().size(), 8u);
}

TEST(InterfaceData, RejectsBadFieldsAndNamesMissingOnes) {
  EXPECT_THROW(fsi::InterfaceData({{"x", 0}}), fsi::UserError);
  EXPECT_THROW(fsi::InterfaceData({{"x", 3}, {"x", 1}}), fsi::UserError);
  const auto d = markers(1);
  try {
    (void)d.field("traction");
    FAIL() << "expected UserError";
  } catch (const fsi::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("present: x, area"), std::string::npos) << e.what();
  }
}

TEST(InterfaceData, SelectByIdFollowsTheOwnedOrder) {
  const auto all = markers(5);
  fsi::IdIndex index;
  index.rebuild(all.ids());
  const std::vector<std::int64_t> owned = {104, 100, 102};
  fsi::InterfaceData mine;
  fsi::select_by_id(all, index, owned, mine);
  ASSERT_EQ(mine.size(), 3u);
  EXPECT_EQ(mine.ids()[0], 104);
  EXPECT_EQ(mine.field("x")[0], 40.0);
  EXPECT_EQ(mine.field("x")[3 * 1 + 2], 2.0);
  EXPECT_EQ(mine.field("area")[2], 1.0);
  const std::vector<std::int64_t> unknown = {100, 7};
  EXPECT_THROW(fsi::select_by_id(all, index, unknown, mine), fsi::UserError);
  // Left at zero instead, and counted: the entry of 7 is zero, that of 102 is copied.
  const std::vector<std::int64_t> partly = {102, 7};
  EXPECT_EQ(fsi::select_by_id(all, index, partly, mine, fsi::MissingIds::Zero), 1u);
  ASSERT_EQ(mine.size(), 2u);
  EXPECT_EQ(mine.ids()[1], 7);
  EXPECT_EQ(mine.field("x")[0], 20.0);
  EXPECT_EQ(mine.field("x")[3], 0.0);
  EXPECT_EQ(mine.field("x")[5], 0.0);
  EXPECT_EQ(mine.field("area")[0], 1.0);
  EXPECT_EQ(mine.field("area")[1], 0.0);
  // IdSelection gives the same positions and follows a changed owned set.
  fsi::IdSelection selection;
  selection.update(all.ids(), partly);
  EXPECT_EQ(selection.found(), 1u);
  EXPECT_EQ(selection.positions()[0], 2);
  EXPECT_EQ(selection.positions()[1], -1);
  fsi::InterfaceData again;
  EXPECT_EQ(fsi::select_by_id(all, selection, partly, again, fsi::MissingIds::Zero), 1u);
  EXPECT_EQ(again.field("x")[2], 22.0);
  EXPECT_THROW(fsi::select_by_id(all, selection, partly, again), fsi::UserError);
  selection.update(all.ids(), owned);
  EXPECT_EQ(selection.found(), 3u);
  EXPECT_EQ(fsi::select_by_id(all, selection, owned, again), 3u);
  EXPECT_EQ(again.field("x")[0], 40.0);
}

TEST(InterfaceData, DuplicateIdsAreRejected) {
  fsi::IdIndex index;
  const std::vector<std::int64_t> ids = {1, 2, 1};
  EXPECT_THROW(index.rebuild(ids), fsi::UserError);
}

TEST(InterfaceData, ConcatLayoutPlacesEachRankInsideEachFieldBlock) {
  const std::vector<std::size_t> counts = {2, 0, 3};
  const std::vector<fsi::FieldSpec> fields = {{"x", 3}, {"area", 1}};
  const auto layout = fsi::concat_layout(counts, fields);
  EXPECT_EQ(layout.total_points, 5u);
  EXPECT_EQ(layout.point_offset, (std::vector<std::size_t>{0, 2, 2}));
  EXPECT_EQ(layout.field_offset, (std::vector<std::size_t>{0, 15}));
  // Concatenating by hand with this layout equals one set with all points.
  fsi::InterfaceData whole(fields, layout.total_points);
  const auto part0 = markers(2);
  auto part2 = markers(3);
  const fsi::InterfaceData* parts[3] = {&part0, nullptr, &part2};
  for (std::size_t r = 0; r < 3; ++r) {
    if (!parts[r]) continue;
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const auto c = static_cast<std::size_t>(fields[f].components);
      const auto src = parts[r]->field(f);
      std::copy(src.begin(), src.end(),
                whole.values().begin() + static_cast<std::ptrdiff_t>(layout.field_offset[f] +
                                                                     layout.point_offset[r] * c));
    }
  }
  EXPECT_EQ(whole.field("x")[3 * 2], 0.0);       // first point of rank 2
  EXPECT_EQ(whole.field("x")[3 * 4 + 1], 21.0);  // its third point, y
  EXPECT_EQ(whole.field("area")[4], 1.0);
}

}  // namespace
