#pragma once
// Second-order central operators on the staggered grid (CaNS `mom_xyz_ad`, `fillps`, `correc`).
// All loops run over interior indices 1..n of the block; ghosts must be up to date.
#include "fluid/field.hpp"
#include "fluid/grid.hpp"

namespace fsi::fluid {

// out = −∇·(u u) + ν∇²u (+ ν∇²u only if with_diffusion), per component at its own faces.
void momentum_rhs(const Velocity& vel, double nu, bool with_diffusion, const Grid& grid,
                  Velocity& out);

// out[c] = ∇²vel[c] (7-point), used for the explicit half of Crank–Nicolson.
void laplacian(const Field& f, const Grid& grid, Field& out);

// div = ∇·u at cell centres.
void divergence(const Velocity& vel, const Grid& grid, Field& div);
// max |∇·u| over this block's cells (no reduction).
double max_abs_divergence_local(const Velocity& vel, const Grid& grid);

// u −= factor ∇φ at every interior face (factor = γΔt/ρ for the projection).
void subtract_gradient(const Field& phi, double factor, const Grid& grid, Velocity& vel);

}  // namespace fsi::fluid

namespace fsi::fluid {

// RK3 increment of one velocity component c (CaNS `rk`):
//   δ = a H + b H_old − g ∂_c p / Δ + source
// added to `target` (accumulate) or written to it, at interior indices.
void rk_increment(const Field& H, const Field& H_old, const Field& p, int c, double a, double b,
                  double g, double source, Field& target, bool accumulate);

// f += value at interior indices.
void add_constant(Field& f, double value);

}  // namespace fsi::fluid
