// Adaptive dynamic relaxation (Kilic & Madenci 2010), equilibrium.hpp. Unit pseudo-time step:
//   v^{n+1/2} = ((2 − c^n) v^{n−1/2} + 2 F^n/λ) / (2 + c^n),  u^{n+1} = u^n + v^{n+1/2},
//   v^{1/2} = F^0/(2λ) at the start of each solve (warm start: u from the last window).
#include <algorithm>
#include <cmath>

#include "fsi/solid/bond_stiffness.hpp"
#include "fsi/solid/equilibrium.hpp"

namespace fsi::solid {

namespace {

using Field = std::array<std::vector<double>, 3>;

class Adr final : public EquilibriumSolver {
 public:
  Adr(SolidModel& m, ForceEvaluator& forces) : m_(m), forces_(forces) {
    const auto no = std::size_t(m.n_own);
    for (int c = 0; c < 3; ++c) {
      f_[std::size_t(c)].assign(no, 0.0);
      f_old_[std::size_t(c)].assign(no, 0.0);
      v_[std::size_t(c)].assign(no, 0.0);
    }
    inv_lambda_.assign(no, 0.0);
  }

  EquilibriumResult solve(double tol, long max_passes) override {
    EquilibriumResult out;
    const std::size_t no = std::size_t(m_.n_own);
    if (lambda_epoch_ != m_.bond_epoch + 1) {
      // λ_i ≥ ¼ Σ_j |K_ij| (Kilic & Madenci eq. 24, unit step); Σ_j |K_ij| ≤ 2 S_i.
      for (std::size_t i = 0; i < no; ++i) {
        const double s = stiffness_row_sum(m_, i);
        inv_lambda_[i] = (m_.motion[i] == Motion::Free && s > 0.0) ? 2.0 / s : 0.0;
      }
      lambda_epoch_ = m_.bond_epoch + 1;
    }
    double rn = 0.0, ref = 0.0;
    if (start_solve(m_, forces_, f_, out, rn, ref)) return out;
    double c = 0.0;
    bool first = true;
    while (rn > tol * ref && out.passes < max_passes) {
      for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t i = 0; i < no; ++i) {
          const double a = f_[k][i] * inv_lambda_[i];
          v_[k][i] = first ? 0.5 * a : ((2.0 - c) * v_[k][i] + 2.0 * a) / (2.0 + c);
        }
      first = false;
      for (std::size_t i = 0; i < no; ++i) {
        m_.x[i] += v_[0][i];
        m_.y[i] += v_[1][i];
        m_.z[i] += v_[2][i];
      }
      for (std::size_t k = 0; k < 3; ++k) std::swap(f_[k], f_old_[k]);
      forces_.forces_no_breaking();
      ++out.passes;
      ++out.outer;
      rn = std::sqrt(equilibrium_residual(m_, f_));
      if (!std::isfinite(rn)) break;
      // Damping from the Rayleigh quotient of the local diagonal stiffness (eq. 28–29).
      double loc[2] = {0.0, 0.0};
      for (std::size_t i = 0; i < no; ++i) {
        if (m_.motion[i] != Motion::Free) continue;
        const double u[3] = {m_.x[i] - m_.X0[i], m_.y[i] - m_.Y0[i], m_.z[i] - m_.Z0[i]};
        for (std::size_t k = 0; k < 3; ++k) {
          const double v = v_[k][i];
          const double kii = v != 0.0 ? -(f_[k][i] - f_old_[k][i]) * inv_lambda_[i] / v : 0.0;
          loc[0] += u[k] * kii * u[k];
          loc[1] += u[k] * u[k];
        }
      }
      double glob[2];
      MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_SUM, m_.comm);
      const double q = glob[1] > 0.0 ? glob[0] / glob[1] : 0.0;
      c = q > 0.0 ? std::min(2.0 * std::sqrt(q), 1.99) : 0.0;
    }
    out.residual_rel = rn / ref;
    out.converged = rn <= tol * ref;
    return out;
  }

 private:
  SolidModel& m_;
  ForceEvaluator& forces_;
  Field f_, f_old_, v_;
  std::vector<double> inv_lambda_;
  std::uint64_t lambda_epoch_ = 0;
};

}  // namespace

std::unique_ptr<EquilibriumSolver> make_adr(SolidModel& m, ForceEvaluator& forces) {
  return std::make_unique<Adr>(m, forces);
}

}  // namespace fsi::solid
