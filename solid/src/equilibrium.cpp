#include "fsi/solid/equilibrium.hpp"

#include <algorithm>
#include <cmath>

namespace fsi::solid {

std::unique_ptr<EquilibriumSolver> make_newton_cg(SolidModel& m, ForceEvaluator& forces);  // equilibrium_cg.cpp
std::unique_ptr<EquilibriumSolver> make_adr(SolidModel& m, ForceEvaluator& forces);        // equilibrium_adr.cpp

std::unique_ptr<EquilibriumSolver> make_equilibrium_solver(QuasiStaticParams::Method method, SolidModel& m,
                                                           ForceEvaluator& forces) {
  switch (method) {
    case QuasiStaticParams::Method::NewtonCg:
      return make_newton_cg(m, forces);
    case QuasiStaticParams::Method::Adr:
      return make_adr(m, forces);
  }
  return nullptr;
}

bool start_solve(SolidModel& m, ForceEvaluator& forces, std::array<std::vector<double>, 3>& r,
                 EquilibriumResult& out, double& rn, double& ref) {
  forces.forces_no_breaking();
  ++out.passes;
  rn = std::sqrt(equilibrium_residual(m, r));
  ref = std::max(std::sqrt(external_load_norm2(m)), rn);
  out.converged = !(ref > 0.0);
  return out.converged;
}

double global_sum(const SolidModel& m, double local) {
  double g = 0.0;
  MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_SUM, m.comm);
  return g;
}

double equilibrium_residual(const SolidModel& m, std::array<std::vector<double>, 3>& r) {
  double s = 0.0;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    const bool free = m.motion[i] == Motion::Free;
    r[0][i] = free ? m.fx[i] + m.ex[i] : 0.0;
    r[1][i] = free ? m.fy[i] + m.ey[i] : 0.0;
    r[2][i] = free ? m.fz[i] + m.ez[i] : 0.0;
    s += r[0][i] * r[0][i] + r[1][i] * r[1][i] + r[2][i] * r[2][i];
  }
  return global_sum(m, s);
}

double external_load_norm2(const SolidModel& m) {
  double s = 0.0;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    if (m.motion[i] == Motion::Free) s += m.ex[i] * m.ex[i] + m.ey[i] * m.ey[i] + m.ez[i] * m.ez[i];
  return global_sum(m, s);
}

}  // namespace fsi::solid
