#include "coupler/scheme_interface_data.hpp"

#include <algorithm>

#include "scheme_bytes.hpp"

namespace fsi::coupling {

std::span<double> InterfaceData::add_field(const std::string& name, int components) {
  InterfaceField* f = find(name);
  if (f == nullptr) {
    fields.push_back({name, components, {}});
    f = &fields.back();
  }
  f->components = components;
  f->values.assign(size() * std::size_t(components), 0.0);
  return f->values;
}

const InterfaceField* InterfaceData::find(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

InterfaceField* InterfaceData::find(const std::string& name) {
  for (auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::size_t value_count(const InterfaceData& data) {
  std::size_t n = 0;
  for (const auto& f : data.fields) n += f.values.size();
  return n;
}

void flatten(const InterfaceData& data, std::span<double> out) {
  FSI_ASSERT(out.size() == value_count(data));
  auto it = out.begin();
  for (const auto& f : data.fields) it = std::copy(f.values.begin(), f.values.end(), it);
}

void unflatten(std::span<const double> in, InterfaceData& data) {
  FSI_ASSERT(in.size() == value_count(data));
  auto it = in.begin();
  for (auto& f : data.fields) {
    std::copy(it, it + std::ptrdiff_t(f.values.size()), f.values.begin());
    it += std::ptrdiff_t(f.values.size());
  }
}

bool same_layout(const InterfaceData& a, const InterfaceData& b) {
  if (a.size() != b.size() || a.fields.size() != b.fields.size()) return false;
  for (std::size_t i = 0; i < a.fields.size(); ++i) {
    const auto& fa = a.fields[i];
    const auto& fb = b.fields[i];
    if (fa.name != fb.name || fa.components != fb.components ||
        fa.values.size() != fb.values.size())
      return false;
  }
  return true;
}

void append_bytes(const InterfaceData& data, std::string& out) {
  bytes::put(out, data.time);
  bytes::put_vector(out, data.ids);
  bytes::put<std::uint64_t>(out, data.fields.size());
  for (const auto& f : data.fields) {
    bytes::put_string(out, f.name);
    bytes::put<std::int32_t>(out, f.components);
    bytes::put_vector(out, f.values);
  }
}

InterfaceData read_bytes(const std::string& in, std::size_t& offset) {
  InterfaceData data;
  data.time = bytes::get<double>(in, offset);
  data.ids = bytes::get_vector<std::int64_t>(in, offset);
  const auto nfields = bytes::get<std::uint64_t>(in, offset);
  for (std::uint64_t i = 0; i < nfields; ++i) {
    InterfaceField f;
    f.name = bytes::get_string(in, offset);
    f.components = bytes::get<std::int32_t>(in, offset);
    f.values = bytes::get_vector<double>(in, offset);
    data.fields.push_back(std::move(f));
  }
  return data;
}

}  // namespace fsi::coupling
