#pragma once
// Interface data: a point set (each point with a stable int64 id, e.g. the solid particle a
// marker belongs to) carrying named fields. Storage is one contiguous, field-major buffer: all
// points of field 0 (components interleaved per point: x0 y0 z0 x1 y1 z1 ...), then field 1, ...
// That buffer is exactly what travels over MPI (docs/protocol.md §4), so no packing step is needed.
// The number of points may change between coupling windows (cracks create new surface).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace fsi {

struct FieldSpec {
  std::string name;
  int components = 1;  // doubles per point: 1 scalar, 3 vector
  bool operator==(const FieldSpec&) const = default;
};

class InterfaceData {
 public:
  InterfaceData() = default;
  explicit InterfaceData(std::vector<FieldSpec> fields, std::size_t point_count = 0);

  // Replaces the field list; values become zero. Throws UserError on duplicate names or
  // components < 1.
  void set_fields(std::vector<FieldSpec> fields);
  // Changes the number of points. Ids and values of the first min(old, new) points are kept,
  // new entries are zero. Reuses capacity (no allocation when shrinking or regrowing).
  void resize(std::size_t point_count);

  std::size_t size() const { return ids_.size(); }
  const std::vector<FieldSpec>& fields() const { return fields_; }
  // Index of a field, or -1.
  int field_index(const std::string& name) const;
  // Sum of the components of all fields (doubles per point).
  int values_per_point() const { return values_per_point_; }

  std::span<std::int64_t> ids() { return ids_; }
  std::span<const std::int64_t> ids() const { return ids_; }
  // One field: size() * components doubles, interleaved per point.
  std::span<double> field(std::size_t index);
  std::span<const double> field(std::size_t index) const;
  // By name; throws UserError naming the field and the ones present.
  std::span<double> field(const std::string& name);
  std::span<const double> field(const std::string& name) const;
  // The whole field-major buffer (size() * values_per_point() doubles).
  std::span<double> values() { return values_; }
  std::span<const double> values() const { return values_; }
  // Offset of field `index` in values() for the current size().
  std::size_t field_offset(std::size_t index) const;

  double time = 0.0;  // s, the time the values belong to

 private:
  std::vector<FieldSpec> fields_;
  std::vector<std::int64_t> ids_;
  std::vector<double> values_;
  std::vector<double> scratch_;  // for resize
  int values_per_point_ = 0;
};

// Positions of ids in a point set, for by-id distribution (each rank takes the entries of the
// ids it owns). Reused across windows: rebuilding keeps the hash table's buckets.
class IdIndex {
 public:
  void rebuild(std::span<const std::int64_t> ids);  // throws UserError on a duplicate id
  // Position of `id`, or -1.
  std::ptrdiff_t find(std::int64_t id) const;

 private:
  std::unordered_map<std::int64_t, std::ptrdiff_t> position_;
};

// What select_by_id does with an owned id that the point set does not contain.
enum class MissingIds {
  Error,  // throw UserError naming the id
  Zero,   // leave the entry at zero (the caller reads the count, or IdSelection::positions)
};

// Copies into `out` (resized to owned.size(), same fields as `from`, same time) the entries of
// `from` for the ids in `owned`, in the order of `owned`; returns how many were found.
// `index` must have been rebuilt from from.ids().
std::size_t select_by_id(const InterfaceData& from, const IdIndex& index,
                         std::span<const std::int64_t> owned, InterfaceData& out,
                         MissingIds missing = MissingIds::Error);

// The positions of a rank's owned ids in an incoming point set, looked up again only when the
// incoming ids or the owned ids changed since the last update (no hashing, no allocation in
// steady windows).
class IdSelection {
 public:
  void update(std::span<const std::int64_t> from_ids, std::span<const std::int64_t> owned);
  // Per owned id (order of `owned`): its position in the incoming set, or -1.
  std::span<const std::ptrdiff_t> positions() const { return positions_; }
  std::size_t found() const { return found_; }

 private:
  IdIndex index_;
  std::vector<std::int64_t> from_ids_, owned_;
  std::vector<std::ptrdiff_t> positions_;
  std::size_t found_ = 0;
  bool valid_ = false;
};

// As above with the positions of `selection` (updated for from.ids() and `owned`).
std::size_t select_by_id(const InterfaceData& from, const IdSelection& selection,
                         std::span<const std::int64_t> owned, InterfaceData& out,
                         MissingIds missing = MissingIds::Error);

// Layout of a concatenation of per-rank parts (rank order) in one field-major buffer: for each
// field f and rank r, the part's values of f start at field_offset[f] + point_offset[r] *
// components[f]. Used by MPI_Gatherv (one call per field) and its unit tests.
struct ConcatLayout {
  std::vector<std::size_t> point_offset;  // per rank, prefix sum of counts
  std::vector<std::size_t> field_offset;  // per field, in the concatenated buffer
  std::size_t total_points = 0;
};
ConcatLayout concat_layout(std::span<const std::size_t> counts_per_rank,
                           const std::vector<FieldSpec>& fields);

}  // namespace fsi
