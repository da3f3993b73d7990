// Modified Newton with preconditioned CG on the reference-linearised bond operator
// (equilibrium.hpp): block-Jacobi, or block-Jacobi plus the aggregation coarse level
// (coarse_space.hpp) added to it (two-level additive: M⁻¹ = D⁻¹ + P A_c⁻¹ Pᵀ, symmetric, no
// bond pass of its own). The preconditioner is rebuilt when bonds changed on any rank (bond_epoch).
#include <algorithm>
#include <cmath>

#include "fsi/solid/bond_stiffness.hpp"
#include "fsi/solid/coarse_space.hpp"
#include "fsi/solid/contact.hpp"
#include "fsi/solid/equilibrium.hpp"

namespace fsi::solid {

namespace {

using Field = std::array<std::vector<double>, 3>;

class NewtonCg final : public EquilibriumSolver {
 public:
  static constexpr int kHalvings = 6;
  static constexpr double kGrowth = 1e3;
  static constexpr long kMaxNewtonSteps = 100;  // the small strains need ~5-20
  // On particles with a broken bond, K + kShift D_i instead of K in the correction (D_i: the
  // diagonal block; per particle, so decomposition-independent): breaking can leave mechanisms
  // (zero modes of the reference-linearised K, e.g. a particle on one bond, whose stiffness is
  // only geometric) on which CG diverges; the shift bounds them. The Newton residual uses the full forces, so the solution is unchanged, but
  // the outer rate slows by ~kShift over the smallest eigenvalue of D⁻¹K (on the intact
  // bench block a shift everywhere cost 24% more passes cold, 40% warm: hence damaged only).
  static constexpr double kShift = 1e-6;
  NewtonCg(SolidModel& m, ForceEvaluator& forces) : m_(m), forces_(forces) {
    if (m.params.qs.preconditioner == QuasiStaticParams::Preconditioner::TwoLevel && m.params.qs.chebyshev_degree <= 0)
      coarse_ = std::make_unique<CoarseSpace>(m.params.qs.aggregate);
    const auto nl = std::size_t(m.n_local), no = std::size_t(m.n_own);
    for (int c = 0; c < 3; ++c) {
      r_[std::size_t(c)].assign(no, 0.0);
      res_[std::size_t(c)].assign(no, 0.0);
      z_[std::size_t(c)].assign(no, 0.0);
      q_[std::size_t(c)].assign(no, 0.0);
      du_[std::size_t(c)].assign(no, 0.0);
      p_[std::size_t(c)].assign(nl, 0.0);
      if (m.params.qs.chebyshev_degree > 0) {
        cr_[std::size_t(c)].assign(no, 0.0);
        cq_[std::size_t(c)].assign(no, 0.0);
        cz_[std::size_t(c)].assign(no, 0.0);
        cd_[std::size_t(c)].assign(nl, 0.0);
      }
    }
  }

  EquilibriumResult solve(double tol, long max_passes) override {
    EquilibriumResult out;
    int stale = precond_epoch_ != m_.bond_epoch + 1 ? 1 : 0;  // +1: epoch 0 never matches a fresh solver
    if (coarse_) MPI_Allreduce(MPI_IN_PLACE, &stale, 1, MPI_INT, MPI_MAX, m_.comm);  // the setup is collective
    if (stale) {
      diagonal_blocks(m_, bond6_);
      precond_epoch_ = m_.bond_epoch + 1;
      shift6_.assign(bond6_.size(), 0.0);
      damaged_.assign(std::size_t(m_.n_own), 0);
      for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i) {
        bool broken = false;
        for (auto b = std::size_t(m_.bonds.row[i]); b < std::size_t(m_.bonds.row[i + 1]); ++b) broken |= m_.bonds.w[b] == 0.0f;
        damaged_[i] = broken;
        if (broken)
          for (std::size_t c = 0; c < 6; ++c) shift6_[6 * i + c] = kShift * bond6_[6 * i + c];
      }
      blocks_from_bonds();
      if (m_.params.qs.chebyshev_degree > 0) estimate_lambda_max();
      if (coarse_) {
        coarse_->setup(m_, damaged_);
        ++out.passes;  // the assembly pass over the bonds (its CPU time is in the solve's)
      }
    }
    out.passes += cheb_passes_;  // (the power iteration of a rebuilt preconditioner)
    cheb_passes_ = 0;
    double rn = 0.0, ref = 0.0;
    if (start_solve(m_, forces_, r_, out, rn, ref)) return out;
    const std::size_t no = std::size_t(m_.n_own);
    while (rn > tol * ref && out.passes < max_passes) {
      const double eta = std::clamp(0.3 * tol * ref / rn, 1e-3, 0.5);
      out.passes += cg(eta, max_passes - out.passes);
      out.passes += cheb_passes_;
      cheb_passes_ = 0;
      // Backtracking: the residual's 2-norm may rise on a good step (a slender beam's first
      // step raises it ~25x; the iteration then converges), but a step that multiplies it by
      // more than kGrowth (large rotations of a damaged body, where the reference tangent is
      // a poor one) is halved (x_old + du/2, /4, ...), at most kHalvings times.
      const double rn_old = rn;
      double applied = 0.0, target = 1.0;  // fraction of du in x now / to try next
      bool stalled = false;
      for (int h = 0;; ++h) {
        const double delta = target - applied;
        for (std::size_t i = 0; i < no; ++i) {
          m_.x[i] += delta * du_[0][i];
          m_.y[i] += delta * du_[1][i];
          m_.z[i] += delta * du_[2][i];
        }
        applied = target;
        forces_.forces_no_breaking();
        ++out.passes;
        rn = std::sqrt(equilibrium_residual(m_, r_));
        if (std::isfinite(rn) && rn < kGrowth * rn_old) break;
        if (h == kHalvings) {  // no acceptable step along du: back to x_old and stop
          for (std::size_t i = 0; i < no; ++i) {
            m_.x[i] -= applied * du_[0][i];
            m_.y[i] -= applied * du_[1][i];
            m_.z[i] -= applied * du_[2][i];
          }
          forces_.forces_no_breaking();
          ++out.passes;
          rn = std::sqrt(equilibrium_residual(m_, r_));
          stalled = true;
          break;
        }
        target *= 0.5;
      }
      ++out.outer;
      if (!std::isfinite(rn) || stalled || out.outer >= kMaxNewtonSteps) break;
    }
    out.residual_rel = rn / ref;
    out.converged = rn <= tol * ref;
    return out;
  }

 private:
  // A contact-list rebuild (contact_ghosts.cpp; in any force evaluation, the line search's too) can
  // add contact ghosts, so n_local can exceed the slots sized before it: the exchange in apply()
  // writes up to n_local. Grows only after such a rebuild, which allocates anyway (on 2 ranks the
  // quasi-static demo overran p_ before).
  void fit_ghost_slots() {
    const auto nl = std::size_t(m_.n_local);
    for (int c = 0; c < 3; ++c) {
      if (p_[std::size_t(c)].size() < nl) p_[std::size_t(c)].resize(nl, 0.0);
      if (m_.params.qs.chebyshev_degree > 0 && cd_[std::size_t(c)].size() < nl) cd_[std::size_t(c)].resize(nl, 0.0);
    }
  }

  // out = (K [+ contact] + shift) in; in has ghost slots (n_local), exchanged here.
  void apply(Field& in, Field& out) {
    fit_ghost_slots();
    (m_.params.qs.tangent == QuasiStaticParams::Tangent::Current ? apply_bond_tangent : apply_bond_stiffness)(
        m_, {in[0].data(), in[1].data(), in[2].data()}, {out[0].data(), out[1].data(), out[2].data()});
    if (contact_)
      add_contact_stiffness(m_, {in[0].data(), in[1].data(), in[2].data()}, {out[0].data(), out[1].data(), out[2].data()});
    for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i) {
      const double* a = &shift6_[6 * i];  // kShift D_i on damaged particles
      const double x = in[0][i], y = in[1][i], z = in[2][i];
      out[0][i] += a[0] * x + a[3] * y + a[4] * z;
      out[1][i] += a[3] * x + a[1] * y + a[5] * z;
      out[2][i] += a[4] * x + a[5] * y + a[2] * z;
    }
  }

  void block_jacobi(const Field& in, Field& out) const {
    for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i) {
      const double* a = &inv6_[6 * i];
      const double x = in[0][i], y = in[1][i], z = in[2][i];
      out[0][i] = a[0] * x + a[3] * y + a[4] * z;
      out[1][i] = a[3] * x + a[1] * y + a[5] * z;
      out[2][i] = a[4] * x + a[5] * y + a[2] * z;
    }
  }

  // Block-Jacobi (degree 0), or the Chebyshev polynomial of degree k in A = D⁻¹K on
  // [λ_max/ratio, λ_max] (Saad, Iterative Methods, Alg. 12.1, from z = 0): z = p(A) D⁻¹ in, a
  // fixed SPD operator; k − 1 operator passes (counted in cheb_passes_).
  void precondition(const Field& in, Field& out) {
    block_jacobi(in, out);
    if (coarse_) coarse_->correct(m_, in, out);
    const int k = m_.params.qs.chebyshev_degree;
    if (k <= 0) return;
    const std::size_t no = std::size_t(m_.n_own);
    const double beta = lambda_max_, alpha = beta / m_.params.qs.chebyshev_ratio;
    const double theta = 0.5 * (beta + alpha), delta = 0.5 * (beta - alpha), sigma = theta / delta;
    double rho = 1.0 / sigma;
    // cr_ = D⁻¹ (in − K z) (preconditioned residual), cd_ = direction; z in out.
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < no; ++i) {
        cr_[c][i] = out[c][i];
        cd_[c][i] = out[c][i] / theta;
        out[c][i] = 0.0;
      }
    for (int j = 0; j < k; ++j) {
      for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < no; ++i) out[c][i] += cd_[c][i];
      if (j == k - 1) break;
      apply(cd_, cq_);
      ++cheb_passes_;
      block_jacobi(cq_, cz_);
      const double rho_new = 1.0 / (2.0 * sigma - rho);
      for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < no; ++i) {
          cr_[c][i] -= cz_[c][i];
          cd_[c][i] = rho_new * rho * cd_[c][i] + 2.0 * rho_new / delta * cr_[c][i];
        }
      rho = rho_new;
    }
  }

  // λ_max of D⁻¹K by power iteration (kPowerIterations passes, counted), × 1.05.
  void estimate_lambda_max() {
    const std::size_t no = std::size_t(m_.n_own);
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < no; ++i) cd_[c][i] = m_.motion[i] == Motion::Free ? 1.0 + 0.1 * double((std::size_t(m_.gid[i]) * 7 + c * 3) % 11) : 0.0;
    double lam = 0.0;
    for (int it = 0; it < kPowerIterations; ++it) {
      apply(cd_, cq_);
      ++cheb_passes_;
      block_jacobi(cq_, cz_);
      // Rayleigh quotient in the D inner product: (d, K d) / (d, D d) ≈ (d·Kd)/(d·D d).
      double loc[2] = {0.0, 0.0};
      for (std::size_t i = 0; i < no; ++i) {
        const double* a = &diag6_[6 * i];
        const double x = cd_[0][i], y = cd_[1][i], z = cd_[2][i];
        loc[0] += x * cq_[0][i] + y * cq_[1][i] + z * cq_[2][i];
        loc[1] += x * (a[0] * x + a[3] * y + a[4] * z) + y * (a[3] * x + a[1] * y + a[5] * z) +
                  z * (a[4] * x + a[5] * y + a[2] * z);
      }
      double g[2];
      MPI_Allreduce(loc, g, 2, MPI_DOUBLE, MPI_SUM, m_.comm);
      lam = g[1] > 0.0 ? g[0] / g[1] : 0.0;
      double nrm = 0.0;
      for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < no; ++i) nrm = std::max(nrm, std::fabs(cz_[c][i]));
      nrm = std::max(nrm, 1e-300);
      double gn = 0.0;
      MPI_Allreduce(&nrm, &gn, 1, MPI_DOUBLE, MPI_MAX, m_.comm);
      for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < no; ++i) cd_[c][i] = cz_[c][i] / gn;
    }
    lambda_max_ = 1.05 * lam;
  }

  double dot(const Field& a, const Field& b) const {
    double s = 0.0;
    for (std::size_t i = 0; i < std::size_t(m_.n_own); ++i)
      s += a[0][i] * b[0][i] + a[1][i] * b[1][i] + a[2][i] * b[2][i];
    return global_sum(m_, s);
  }

  // diag6_ = D (bonds [+ contact]) and inv6_ its block inverse.
  void blocks_from_bonds() {
    diag6_ = bond6_;
    if (contact_) add_contact_diagonal_blocks(m_, diag6_);
    inv6_ = diag6_;
    invert_blocks(inv6_);
  }

  // K du = r to ‖res‖ ≤ eta ‖r‖ (du = 0 start); returns the linearised passes used.
  long cg(double eta, long budget) {
    const std::size_t no = std::size_t(m_.n_own);
    if (contact_) blocks_from_bonds();  // the active contacts of the current iterate
    for (int c = 0; c < 3; ++c) {
      std::fill(du_[std::size_t(c)].begin(), du_[std::size_t(c)].end(), 0.0);
      std::copy(r_[std::size_t(c)].begin(), r_[std::size_t(c)].end(), res_[std::size_t(c)].begin());
    }
    precondition(res_, z_);
    for (int c = 0; c < 3; ++c) std::copy(z_[std::size_t(c)].begin(), z_[std::size_t(c)].end(), p_[std::size_t(c)].begin());
    double rz = dot(res_, z_);
    const double stop2 = eta * eta * dot(res_, res_);
    long it = 0;
    while (it < budget) {
      apply(p_, q_);
      ++it;
      double loc[1] = {0.0};
      for (std::size_t i = 0; i < no; ++i) loc[0] += p_[0][i] * q_[0][i] + p_[1][i] * q_[1][i] + p_[2][i] * q_[2][i];
      const double pq = global_sum(m_, loc[0]);
      if (!(pq > 0.0)) break;
      const double alpha = rz / pq;
      double rr_loc = 0.0;
      for (int c = 0; c < 3; ++c) {
        auto& d = du_[std::size_t(c)];
        auto& e = res_[std::size_t(c)];
        const auto& pc = p_[std::size_t(c)];
        const auto& qc = q_[std::size_t(c)];
        for (std::size_t i = 0; i < no; ++i) {
          d[i] += alpha * pc[i];
          e[i] -= alpha * qc[i];
          rr_loc += e[i] * e[i];
        }
      }
      if (global_sum(m_, rr_loc) <= stop2) break;
      precondition(res_, z_);
      const double rz_new = dot(res_, z_);
      const double beta = rz_new / rz;
      rz = rz_new;
      for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < no; ++i) p_[std::size_t(c)][i] = z_[std::size_t(c)][i] + beta * p_[std::size_t(c)][i];
    }
    return it;
  }

  SolidModel& m_;
  ForceEvaluator& forces_;
  std::unique_ptr<CoarseSpace> coarse_;  // two-level: the aggregation coarse level
  const bool contact_ = m_.params.contact && m_.params.qs.contact_tangent;
  std::vector<double> bond6_, diag6_, inv6_;
  std::uint64_t precond_epoch_ = 0;
  std::vector<std::uint8_t> damaged_;  // particles with a broken bond (not in the coarse space)
  std::vector<double> shift6_;  // kShift D_i for particles with a broken bond, else 0
  Field r_, res_, z_, q_, du_, p_;  // p_ has ghost slots (n_local)
  Field cr_, cd_, cq_, cz_;          // Chebyshev scratch (cd_ with ghost slots)
  double lambda_max_ = 2.0;
  long cheb_passes_ = 0;
  static constexpr int kPowerIterations = 20;
};

}  // namespace

std::unique_ptr<EquilibriumSolver> make_newton_cg(SolidModel& m, ForceEvaluator& forces) {
  return std::make_unique<NewtonCg>(m, forces);
}

}  // namespace fsi::solid
