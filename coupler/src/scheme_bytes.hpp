#pragma once
// Little helpers to write and read plain values as bytes (checkpoints of the coupling state;
// bitwise exact, same machine). Private to fsi_coupling.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "fsi/error.hpp"

namespace fsi::coupling::bytes {

template <class T>
void put(std::string& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

inline void put_string(std::string& out, const std::string& s) {
  put<std::uint64_t>(out, s.size());
  out.append(s);
}

template <class T>
void put_vector(std::string& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put<std::uint64_t>(out, v.size());
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

inline void need(const std::string& in, std::size_t offset, std::size_t n) {
  if (offset + n > in.size())
    throw fsi::UserError("coupling state bytes are truncated or corrupt (checkpoint damaged?)");
}

template <class T>
T get(const std::string& in, std::size_t& offset) {
  static_assert(std::is_trivially_copyable_v<T>);
  need(in, offset, sizeof(T));
  T value;
  std::memcpy(&value, in.data() + offset, sizeof(T));
  offset += sizeof(T);
  return value;
}

inline std::string get_string(const std::string& in, std::size_t& offset) {
  const auto n = get<std::uint64_t>(in, offset);
  need(in, offset, n);
  std::string s = in.substr(offset, n);
  offset += n;
  return s;
}

template <class T>
std::vector<T> get_vector(const std::string& in, std::size_t& offset) {
  const auto n = get<std::uint64_t>(in, offset);
  need(in, offset, n * sizeof(T));
  std::vector<T> v(n);
  if (n > 0) std::memcpy(v.data(), in.data() + offset, n * sizeof(T));
  offset += n * sizeof(T);
  return v;
}

}  // namespace fsi::coupling::bytes
