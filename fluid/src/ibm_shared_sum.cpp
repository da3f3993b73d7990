#include "fluid/ibm_shared_sum.hpp"

#include <algorithm>

namespace fsi::fluid {

SharedSum::SharedSum(MPI_Comm comm) : comm_(comm) { MPI_Comm_size(comm, &size_); }

void SharedSum::set_items(std::span<const char> touches, int width) {
  width_ = width;
  touches_.assign(touches.begin(), touches.end());
  count_.resize(touches.size());
  for (std::size_t i = 0; i < touches.size(); ++i) count_[i] = touches[i] ? 1 : 0;
  if (size_ > 1 && !count_.empty())
    MPI_Allreduce(MPI_IN_PLACE, count_.data(), int(count_.size()), MPI_INT, MPI_SUM, comm_);
  shared_.clear();
  for (std::size_t i = 0; i < count_.size(); ++i)
    if (count_[i] > 1) shared_.push_back(i);
  buffer_.resize(shared_.size() * std::size_t(width_));
}

void SharedSum::reduce(std::span<double> values) {
  if (shared_.empty()) return;  // same on every rank: all skip together
  const std::size_t w = std::size_t(width_);
  for (std::size_t s = 0; s < shared_.size(); ++s)
    for (std::size_t k = 0; k < w; ++k)
      buffer_[s * w + k] = touches_[shared_[s]] ? values[shared_[s] * w + k] : 0.0;
  MPI_Allreduce(MPI_IN_PLACE, buffer_.data(), int(buffer_.size()), MPI_DOUBLE, MPI_SUM, comm_);
  for (std::size_t s = 0; s < shared_.size(); ++s)
    if (touches_[shared_[s]])
      std::copy_n(buffer_.begin() + std::ptrdiff_t(s * w), w, values.begin() + std::ptrdiff_t(shared_[s] * w));
}

}  // namespace fsi::fluid
