#include "coupler/interface_ops.hpp"

#include <algorithm>
#include <vector>

#include "scheme_bytes.hpp"

namespace fsi::coupling {

bool same_layout(const InterfaceData& a, const InterfaceData& b) {
  return a.size() == b.size() && a.fields() == b.fields();
}

void append_bytes(const InterfaceData& data, std::string& out) {
  bytes::put(out, data.time);
  bytes::put_vector(out, std::vector<std::int64_t>(data.ids().begin(), data.ids().end()));
  bytes::put<std::uint64_t>(out, data.fields().size());
  for (std::size_t f = 0; f < data.fields().size(); ++f) {
    bytes::put_string(out, data.fields()[f].name);
    bytes::put<std::int32_t>(out, data.fields()[f].components);
    const auto v = data.field(f);
    bytes::put_vector(out, std::vector<double>(v.begin(), v.end()));
  }
}

InterfaceData read_bytes(const std::string& in, std::size_t& offset) {
  const double time = bytes::get<double>(in, offset);
  const auto ids = bytes::get_vector<std::int64_t>(in, offset);
  const auto nfields = bytes::get<std::uint64_t>(in, offset);
  std::vector<FieldSpec> specs;
  std::vector<std::vector<double>> values;
  for (std::uint64_t i = 0; i < nfields; ++i) {
    FieldSpec f;
    f.name = bytes::get_string(in, offset);
    f.components = bytes::get<std::int32_t>(in, offset);
    values.push_back(bytes::get_vector<double>(in, offset));
    if (f.components < 1 || values.back().size() != ids.size() * std::size_t(f.components))
      throw UserError("coupling state bytes are corrupt (checkpoint damaged?): field '" + f.name +
                      "' does not match its point count");
    specs.push_back(std::move(f));
  }
  InterfaceData data(std::move(specs), ids.size());
  data.time = time;
  std::copy(ids.begin(), ids.end(), data.ids().begin());
  for (std::size_t f = 0; f < values.size(); ++f) std::copy(values[f].begin(), values[f].end(), data.field(f).begin());
  return data;
}

}  // namespace fsi::coupling
