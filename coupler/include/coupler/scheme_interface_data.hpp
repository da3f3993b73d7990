#pragma once
// Interface data as the coupling schemes see it: a point set with int64 ids and named fields
// (interleaved components), plus the few operations the schemes need (flatten for the
// accelerations, size checks, blow-up scans). Temporary stand-in with the same shape as the
// transport's fsi::InterfaceData (common/include/fsi/interface_data.hpp); this is the only
// file to change when that lands.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace fsi::coupling {

struct InterfaceField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // point-major: values[p * components + c]
};

struct InterfaceData {
  double time = 0.0;  // s
  std::vector<std::int64_t> ids;
  std::vector<InterfaceField> fields;

  std::size_t size() const { return ids.size(); }
  // Adds (or resets) a field of `components` values per point, zero-filled; returns its values.
  std::span<double> add_field(const std::string& name, int components);
  const InterfaceField* find(const std::string& name) const;
  InterfaceField* find(const std::string& name);
};

// Total number of doubles over all fields.
std::size_t value_count(const InterfaceData& data);
// Copies all field values, field after field, into `out` (size value_count) and back.
void flatten(const InterfaceData& data, std::span<double> out);
void unflatten(std::span<const double> in, InterfaceData& data);
// Same point count, same fields with the same components (values may differ).
bool same_layout(const InterfaceData& a, const InterfaceData& b);
// Bytes for checkpoints (bitwise exact), and back.
void append_bytes(const InterfaceData& data, std::string& bytes);
InterfaceData read_bytes(const std::string& bytes, std::size_t& offset);

}  // namespace fsi::coupling
