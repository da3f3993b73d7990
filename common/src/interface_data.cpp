#include "fsi/interface_data.hpp"

#include <algorithm>
#include <set>

#include "fsi/error.hpp"

namespace fsi {

InterfaceData::InterfaceData(std::vector<FieldSpec> fields, std::size_t point_count) {
  set_fields(std::move(fields));
  resize(point_count);
}

void InterfaceData::set_fields(std::vector<FieldSpec> fields) {
  std::set<std::string> names;
  int per_point = 0;
  for (const auto& f : fields) {
    if (f.components < 1)
      throw UserError("interface field '" + f.name + "' has " + std::to_string(f.components) +
                      " components; it needs at least 1");
    if (!names.insert(f.name).second)
      throw UserError("interface field '" + f.name + "' is listed twice");
    per_point += f.components;
  }
  fields_ = std::move(fields);
  values_per_point_ = per_point;
  values_.assign(ids_.size() * static_cast<std::size_t>(per_point), 0.0);
}

void InterfaceData::resize(std::size_t point_count) {
  const std::size_t old_count = ids_.size();
  if (point_count == old_count) return;
  const std::size_t kept = std::min(old_count, point_count);
  // Field-major layout: every field's block moves, so go through a scratch copy.
  scratch_.assign(values_.begin(), values_.end());
  ids_.resize(point_count, 0);
  values_.assign(point_count * static_cast<std::size_t>(values_per_point_), 0.0);
  std::size_t old_offset = 0;
  std::size_t new_offset = 0;
  for (const auto& f : fields_) {
    const auto c = static_cast<std::size_t>(f.components);
    std::copy_n(scratch_.begin() + static_cast<std::ptrdiff_t>(old_offset), kept * c,
                values_.begin() + static_cast<std::ptrdiff_t>(new_offset));
    old_offset += old_count * c;
    new_offset += point_count * c;
  }
}

int InterfaceData::field_index(const std::string& name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::size_t InterfaceData::field_offset(std::size_t index) const {
  FSI_ASSERT(index < fields_.size());
  std::size_t offset = 0;
  for (std::size_t i = 0; i < index; ++i)
    offset += ids_.size() * static_cast<std::size_t>(fields_[i].components);
  return offset;
}

std::span<double> InterfaceData::field(std::size_t index) {
  const auto n = ids_.size() * static_cast<std::size_t>(fields_.at(index).components);
  return std::span<double>(values_).subspan(field_offset(index), n);
}

std::span<const double> InterfaceData::field(std::size_t index) const {
  const auto n = ids_.size() * static_cast<std::size_t>(fields_.at(index).components);
  return std::span<const double>(values_).subspan(field_offset(index), n);
}

namespace {
[[noreturn]] void missing_field(const std::string& name, const std::vector<FieldSpec>& fields) {
  std::string present;
  for (const auto& f : fields) present += (present.empty() ? "" : ", ") + f.name;
  throw UserError("interface data have no field '" + name +
                  "' (present: " + (present.empty() ? "none" : present) + ")");
}
}  // namespace

std::span<double> InterfaceData::field(const std::string& name) {
  const int i = field_index(name);
  if (i < 0) missing_field(name, fields_);
  return field(static_cast<std::size_t>(i));
}

std::span<const double> InterfaceData::field(const std::string& name) const {
  const int i = field_index(name);
  if (i < 0) missing_field(name, fields_);
  return field(static_cast<std::size_t>(i));
}

void IdIndex::rebuild(std::span<const std::int64_t> ids) {
  position_.clear();
  position_.reserve(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!position_.emplace(ids[i], static_cast<std::ptrdiff_t>(i)).second)
      throw UserError("interface point id " + std::to_string(ids[i]) +
                      " appears twice in one exchange");
  }
}

std::ptrdiff_t IdIndex::find(std::int64_t id) const {
  const auto it = position_.find(id);
  return it == position_.end() ? -1 : it->second;
}

namespace {
// Copies the entries of `from` at position(k) into out's entry k (zeros where position(k) < 0).
template <class Position>
std::size_t copy_selected(const InterfaceData& from, std::span<const std::int64_t> owned,
                          InterfaceData& out, MissingIds missing, Position&& position) {
  if (out.fields() != from.fields()) out.set_fields(from.fields());
  out.resize(owned.size());
  out.time = from.time;
  std::copy(owned.begin(), owned.end(), out.ids().begin());
  std::size_t found = 0;
  for (std::size_t k = 0; k < owned.size(); ++k) {
    const std::ptrdiff_t pos = position(k);
    if (pos < 0 && missing == MissingIds::Error)
      throw UserError("interface point id " + std::to_string(owned[k]) +
                      " is owned by this rank but missing from the data sent by the coupler (" +
                      std::to_string(from.size()) + " points)");
    found += pos >= 0 ? 1 : 0;
    for (std::size_t f = 0; f < from.fields().size(); ++f) {
      const auto c = static_cast<std::size_t>(from.fields()[f].components);
      const auto dst = out.field(f).begin() + static_cast<std::ptrdiff_t>(k * c);
      if (pos < 0)
        std::fill_n(dst, c, 0.0);
      else
        std::copy_n(from.field(f).begin() + pos * static_cast<std::ptrdiff_t>(c), c, dst);
    }
  }
  return found;
}
}  // namespace

std::size_t select_by_id(const InterfaceData& from, const IdIndex& index,
                         std::span<const std::int64_t> owned, InterfaceData& out,
                         MissingIds missing) {
  return copy_selected(from, owned, out, missing, [&](std::size_t k) { return index.find(owned[k]); });
}

void IdSelection::update(std::span<const std::int64_t> from_ids, std::span<const std::int64_t> owned) {
  if (valid_ && std::equal(from_ids.begin(), from_ids.end(), from_ids_.begin(), from_ids_.end()) &&
      std::equal(owned.begin(), owned.end(), owned_.begin(), owned_.end()))
    return;
  valid_ = false;
  index_.rebuild(from_ids);
  from_ids_.assign(from_ids.begin(), from_ids.end());
  owned_.assign(owned.begin(), owned.end());
  positions_.resize(owned.size());
  found_ = 0;
  for (std::size_t k = 0; k < owned.size(); ++k) {
    positions_[k] = index_.find(owned[k]);
    found_ += positions_[k] >= 0 ? 1 : 0;
  }
  valid_ = true;
}

std::size_t select_by_id(const InterfaceData& from, const IdSelection& selection,
                         std::span<const std::int64_t> owned, InterfaceData& out,
                         MissingIds missing) {
  FSI_ASSERT(selection.positions().size() == owned.size());
  return copy_selected(from, owned, out, missing, [&](std::size_t k) { return selection.positions()[k]; });
}

ConcatLayout concat_layout(std::span<const std::size_t> counts_per_rank,
                           const std::vector<FieldSpec>& fields) {
  ConcatLayout layout;
  layout.point_offset.resize(counts_per_rank.size());
  for (std::size_t r = 0; r < counts_per_rank.size(); ++r) {
    layout.point_offset[r] = layout.total_points;
    layout.total_points += counts_per_rank[r];
  }
  layout.field_offset.resize(fields.size());
  std::size_t offset = 0;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    layout.field_offset[f] = offset;
    offset += layout.total_points * static_cast<std::size_t>(fields[f].components);
  }
  return layout;
}

}  // namespace fsi
