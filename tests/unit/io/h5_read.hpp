#pragma once
// Test helper: serial read-back of a whole HDF5 dataset or root attribute (independent of the
// writer's code path: default sec2 driver, no MPI-IO).
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace fsi::test {

template <class T>
struct H5Array {
  std::vector<hsize_t> dims;
  std::vector<T> values;
};

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else
    return H5T_NATIVE_INT64;
}

template <class T>
H5Array<T> read_dataset(const std::filesystem::path& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file.string());
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (d < 0) {
    H5Fclose(f);
    throw std::runtime_error("no dataset " + name);
  }
  const hid_t s = H5Dget_space(d);
  H5Array<T> out;
  out.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
  H5Sget_simple_extent_dims(s, out.dims.data(), nullptr);
  out.values.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  if (!out.values.empty())
    H5Dread(d, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data());
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

template <class T>
T read_attribute(const std::filesystem::path& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file.string());
  const hid_t a = H5Aopen(f, name.c_str(), H5P_DEFAULT);
  T value{};
  if (a >= 0) {
    H5Aread(a, native_type<T>(), &value);
    H5Aclose(a);
  }
  H5Fclose(f);
  if (a < 0) throw std::runtime_error("no attribute " + name);
  return value;
}

inline std::string read_string_attribute(const std::filesystem::path& file,
                                         const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t a = H5Aopen(f, name.c_str(), H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  std::string value(H5Tget_size(t), '\0');
  H5Aread(a, t, value.data());
  H5Tclose(t);
  H5Aclose(a);
  H5Fclose(f);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

}  // namespace fsi::test
