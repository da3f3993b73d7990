// IQN-ILS (Degroote, Bathe & Vierendeels 2009): least-squares quasi-Newton on the residual
// r = H(x) - x. Columns V_i = r_{i+1} - r_i, W_i = H(x_{i+1}) - H(x_i) from consecutive
// iterations of this window and of up to `reuse_windows` previous ones, newest first; the
// reused ones are dropped in a window whose residual grows from one iteration to the next.
// Filter (QR1-like, Haelterman et al. 2016): Gram-Schmidt (twice, for orthogonality in finite
// precision) newest first; a column whose orthogonal part is below filter_limit x its own norm
// is nearly dependent on newer ones and is dropped for good. Then R alpha = -Q^T r_k and
// x_{k+1} = H(x_k) + W alpha. Storage is allocated when the vector size changes, not per
// iteration.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "acceleration_methods.hpp"
#include "scheme_bytes.hpp"

namespace fsi::coupling {
namespace {

class IqnIls final : public Acceleration {
 public:
  explicit IqnIls(const AccelerationSettings& s)
      : omega0_(s.relaxation),
        reuse_(std::max(0, s.reuse_windows)),
        filter_(s.filter_limit),
        max_cols_(std::max(1, s.max_columns)) {}

  std::string name() const override { return "iqn-ils"; }
  int columns() const override { return cols_; }

  void compute(int iteration, std::span<const double> x, std::span<const double> h,
               std::span<double> next) override {
    const Eigen::Index n = Eigen::Index(x.size());
    if (n != V_.rows()) resize(n);  // point set changed: history dropped
    Eigen::Map<const Eigen::VectorXd> xv(x.data(), n);
    Eigen::Map<const Eigen::VectorXd> hv(h.data(), n);
    r_ = hv - xv;
    if (iteration > 0 && has_prev_) {
      // Reused columns describe earlier windows' interface maps; when the residual grew they
      // no longer fit this window's (e.g. geometry that changed between windows), so they are
      // dropped and the iteration goes on with this window's own secants.
      if (r_.squaredNorm() > r_prev_.squaredNorm()) drop_reused_columns();
      shift_columns();
      V_.col(0) = r_ - r_prev_;
      W_.col(0) = hv - h_prev_;
    }
    r_prev_ = r_;
    h_prev_ = hv;
    has_prev_ = true;
    Eigen::Map<Eigen::VectorXd> out(next.data(), n);
    if (filter_and_solve()) {
      out = hv;
      out.noalias() -= W_.leftCols(cols_) * alpha_.head(cols_);
    } else {
      out = xv + omega0_ * r_;
    }
  }

  void window_done() override {
    has_prev_ = false;
    ++window_counter_;
    int kept = 0;
    for (int j = 0; j < cols_; ++j) {
      if (window_counter_ - tag_[std::size_t(j)] > reuse_) continue;
      if (kept != j) {
        V_.col(kept) = V_.col(j);
        W_.col(kept) = W_.col(j);
        tag_[std::size_t(kept)] = tag_[std::size_t(j)];
      }
      ++kept;
    }
    cols_ = kept;
  }

  void rescale(std::span<const double> factor) override {
    if (Eigen::Index(factor.size()) != V_.rows()) return;  // size change drops history anyway
    const Eigen::Map<const Eigen::VectorXd> f(factor.data(), Eigen::Index(factor.size()));
    for (int j = 0; j < cols_; ++j) {
      V_.col(j).array() *= f.array();
      W_.col(j).array() *= f.array();
    }
    r_prev_.array() *= f.array();
    h_prev_.array() *= f.array();
  }

  std::string save() const override {
    std::string out;
    bytes::put<std::int64_t>(out, V_.rows());
    bytes::put<std::int32_t>(out, cols_);
    bytes::put<std::int64_t>(out, window_counter_);
    bytes::put<std::uint8_t>(out, has_prev_ ? 1 : 0);
    const auto put_block = [&](const Eigen::MatrixXd& m, int cols) {
      std::vector<double> v(std::size_t(m.rows() * cols));
      Eigen::Map<Eigen::MatrixXd>(v.data(), m.rows(), cols) = m.leftCols(cols);
      bytes::put_vector(out, v);
    };
    put_block(V_, cols_);
    put_block(W_, cols_);
    bytes::put_vector(out, std::vector<std::int64_t>(tag_.begin(), tag_.begin() + cols_));
    bytes::put_vector(out, std::vector<double>(r_prev_.data(), r_prev_.data() + r_prev_.size()));
    bytes::put_vector(out, std::vector<double>(h_prev_.data(), h_prev_.data() + h_prev_.size()));
    return out;
  }

  void load(const std::string& in) override {
    std::size_t off = 0;
    const auto n = bytes::get<std::int64_t>(in, off);
    resize(n);
    cols_ = bytes::get<std::int32_t>(in, off);
    window_counter_ = bytes::get<std::int64_t>(in, off);
    has_prev_ = bytes::get<std::uint8_t>(in, off) != 0;
    const auto v = bytes::get_vector<double>(in, off);
    const auto w = bytes::get_vector<double>(in, off);
    const auto t = bytes::get_vector<std::int64_t>(in, off);
    const auto rp = bytes::get_vector<double>(in, off);
    const auto hp = bytes::get_vector<double>(in, off);
    if (cols_ < 0 || cols_ > max_cols_ || v.size() != std::size_t(n * cols_) ||
        w.size() != v.size() || t.size() != std::size_t(cols_) || rp.size() != std::size_t(n) ||
        hp.size() != std::size_t(n))
      throw UserError("IQN-ILS state in the checkpoint does not match the settings (max_columns?)");
    V_.leftCols(cols_) = Eigen::Map<const Eigen::MatrixXd>(v.data(), n, cols_);
    W_.leftCols(cols_) = Eigen::Map<const Eigen::MatrixXd>(w.data(), n, cols_);
    std::copy(t.begin(), t.end(), tag_.begin());
    r_prev_ = Eigen::Map<const Eigen::VectorXd>(rp.data(), n);
    h_prev_ = Eigen::Map<const Eigen::VectorXd>(hp.data(), n);
  }

 private:
  void resize(Eigen::Index n) {
    V_.setZero(n, max_cols_);
    W_.setZero(n, max_cols_);
    Q_.setZero(n, max_cols_);
    R_.setZero(max_cols_, max_cols_);
    alpha_.setZero(max_cols_);
    rhs_.setZero(max_cols_);
    q_.setZero(n);
    r_.setZero(n);
    r_prev_.setZero(n);
    h_prev_.setZero(n);
    tag_.assign(std::size_t(max_cols_), 0);
    cols_ = 0;
    has_prev_ = false;
  }

  void drop_reused_columns() {
    for (int j = cols_ - 1; j >= 0; --j)
      if (tag_[std::size_t(j)] < window_counter_) remove_column(j);
  }
  // Makes room for a new newest column 0 (the oldest falls off when full).
  void shift_columns() {
    const int last = std::min(cols_, max_cols_ - 1);
    for (int j = last; j > 0; --j) {
      V_.col(j) = V_.col(j - 1);
      W_.col(j) = W_.col(j - 1);
      tag_[std::size_t(j)] = tag_[std::size_t(j - 1)];
    }
    tag_[0] = window_counter_;
    cols_ = last + 1;
  }

  void remove_column(int j) {
    for (int i = j; i + 1 < cols_; ++i) {
      V_.col(i) = V_.col(i + 1);
      W_.col(i) = W_.col(i + 1);
      tag_[std::size_t(i)] = tag_[std::size_t(i + 1)];
    }
    --cols_;
  }

  // QR of V with filtering; solves R alpha = Q^T r_ (the update is then H - W alpha, the
  // sign folded in so no temporary is needed). False when no column is left.
  bool filter_and_solve() {
    int k = 0;  // columns accepted into Q
    int j = 0;
    while (j < cols_) {
      q_ = V_.col(j);
      const double norm0 = q_.norm();
      R_.col(k).setZero();
      for (int pass = 0; pass < 2; ++pass) {
        for (int i = 0; i < k; ++i) {
          const double c = Q_.col(i).dot(q_);
          R_(i, k) += c;
          q_ -= c * Q_.col(i);
        }
      }
      const double norm = q_.norm();
      if (!(norm0 > 0.0) || norm < filter_ * norm0) {
        remove_column(j);  // nearly dependent on newer columns
        continue;
      }
      R_(k, k) = norm;
      Q_.col(k) = q_ / norm;
      ++k;
      ++j;
    }
    if (k == 0) return false;
    rhs_.head(k).noalias() = Q_.leftCols(k).transpose() * r_;
    alpha_.head(k) = rhs_.head(k);
    R_.topLeftCorner(k, k).triangularView<Eigen::Upper>().solveInPlace(alpha_.head(k));
    return true;
  }

  double omega0_;
  int reuse_;
  double filter_;
  int max_cols_;
  Eigen::MatrixXd V_, W_, Q_, R_;
  Eigen::VectorXd alpha_, rhs_, q_, r_, r_prev_, h_prev_;
  std::vector<std::int64_t> tag_;
  int cols_ = 0;
  std::int64_t window_counter_ = 0;
  bool has_prev_ = false;
};

}  // namespace

std::unique_ptr<Acceleration> make_iqn_ils(const AccelerationSettings& settings) {
  return std::make_unique<IqnIls>(settings);
}

}  // namespace fsi::coupling
