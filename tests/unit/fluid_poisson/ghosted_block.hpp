#pragma once
// A minimal stand-in with fluid::Field's interface and layout (one ghost layer, x fastest,
// interior 1..n), so these tests depend only on the solver's own files.
#include <cstddef>
#include <vector>

namespace fsi::fluid::test {

class Block {
 public:
  Block(int nx, int ny, int nz)
      : nx_(nx),
        ny_(ny),
        nz_(nz),
        sy_(std::size_t(nx) + 2),
        sz_(sy_ * (std::size_t(ny) + 2)),
        data_(sz_ * (std::size_t(nz) + 2), 0.0) {}
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + sy_ * std::size_t(j) + sz_ * std::size_t(k);
  }
  double& operator()(int i, int j, int k) { return data_[index(i, j, k)]; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  std::size_t stride_y() const { return sy_; }
  std::size_t stride_z() const { return sz_; }
  double* data() { return data_.data(); }
  void fill(double v) {
    for (auto& x : data_) x = v;
  }

 private:
  int nx_, ny_, nz_;
  std::size_t sy_, sz_;
  std::vector<double> data_;
};

}  // namespace fsi::fluid::test
