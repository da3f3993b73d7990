#pragma once
// Initial conditions: rest, 2D Taylor–Green vortex in x–y, steady plane Poiseuille.
#include <string>

#include "fluid/bc.hpp"
#include "fluid/grid.hpp"
#include "fluid/settings.hpp"
#include "fluid/state.hpp"

namespace fsi::fluid {

enum class InitKind { Rest, TaylorGreen, Poiseuille };
InitKind parse_init_kind(const std::string& name);

struct InitOptions {
  InitKind kind = InitKind::Rest;
  double velocity = 1.0;  // m/s: Taylor–Green amplitude U0; Poiseuille uses bulk_velocity
};

// Taylor–Green: u = U0 sin(ax) cos(by), v = −U0 (a/b) cos(ax) sin(by), a = 2π/Lx, b = 2π/Ly,
// p = −ρU0²/4 (cos 2ax + (a/b)² cos 2by); decays as exp(−ν(a²+b²)t) (p twice as fast).
// Poiseuille: parabola across the wall-bounded direction other than flow_dir, bulk velocity
// settings.bulk_velocity (uniform when no such walls).
void initialise(FluidState& s, const Grid& grid, const BoundaryConditions& bc,
                const FluidSettings& settings, const InitOptions& options);

// Exact Taylor–Green fields at time t at the staggered positions of component c (0, 1) or the
// pressure (c = 3).
double taylor_green(int c, double x, double y, double t, const Grid& grid, double nu, double rho,
                    double u0);

}  // namespace fsi::fluid
