#pragma once
// A local block of one scalar on the staggered grid with one ghost layer per side.
// Layout: x fastest, index (i, j, k) with i in [0, nx+1] (0 and nx+1 are ghosts). Cell-centred
// values (p) sit at ((i-1/2)Δ, ...); u(i,j,k) sits on the east face of cell i (x = iΔ), v on the
// north face (y = jΔ), w on the top face (z = kΔ), so index 0 of a face array is the face of
// the low boundary of this block and index n the face of its high boundary.
#include <cstddef>
#include <span>
#include <vector>

namespace fsi::fluid {

class Field {
 public:
  Field() = default;
  Field(int nx, int ny, int nz)
      : nx_(nx), ny_(ny), nz_(nz), sy_(std::size_t(nx) + 2),
        sz_((std::size_t(nx) + 2) * (std::size_t(ny) + 2)),
        data_(sz_ * (std::size_t(nz) + 2), 0.0) {}

  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + sy_ * std::size_t(j) + sz_ * std::size_t(k);
  }
  double& operator()(int i, int j, int k) { return data_[index(i, j, k)]; }
  double operator()(int i, int j, int k) const { return data_[index(i, j, k)]; }

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  std::size_t stride_y() const { return sy_; }
  std::size_t stride_z() const { return sz_; }
  double* data() { return data_.data(); }
  const double* data() const { return data_.data(); }
  std::size_t size() const { return data_.size(); }
  std::span<double> span() { return data_; }
  std::span<const double> span() const { return data_; }
  void fill(double v) {
    for (auto& x : data_) x = v;
  }

 private:
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::size_t sy_ = 0, sz_ = 0;
  std::vector<double> data_;
};

// The three velocity components (same block shape, staggered positions).
struct Velocity {
  Field u, v, w;
  Velocity() = default;
  Velocity(int nx, int ny, int nz) : u(nx, ny, nz), v(nx, ny, nz), w(nx, ny, nz) {}
  Field& operator[](int d) { return d == 0 ? u : (d == 1 ? v : w); }
  const Field& operator[](int d) const { return d == 0 ? u : (d == 1 ? v : w); }
};

}  // namespace fsi::fluid
