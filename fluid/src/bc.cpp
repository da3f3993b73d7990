// Ghost-cell and boundary-face updates per face kind (see bc.hpp for the conventions).
#include "fluid/bc.hpp"

#include "fsi/error.hpp"

namespace fsi::fluid {
namespace {

// Calls fn(index_on_plane_a, index_on_plane_b, t1_index, t2_index) for every point of the
// extended plane (ghosts included) normal to d, at plane index a and the neighbour plane b.
template <class Fn>
void for_plane(const Field& f, int d, int a, int b, Fn&& fn) {
  const int n[3] = {f.nx(), f.ny(), f.nz()};
  const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
  int idx[3];
  for (int q = 0; q <= n[d2] + 1; ++q)
    for (int p = 0; p <= n[d1] + 1; ++p) {
      idx[d1] = p;
      idx[d2] = q;
      idx[d] = a;
      const std::size_t ia = f.index(idx[0], idx[1], idx[2]);
      idx[d] = b;
      const std::size_t ib = f.index(idx[0], idx[1], idx[2]);
      fn(ia, ib, p, q);
    }
}

}  // namespace

bool BoundaryConditions::has_outflow() const {
  for (const auto& f : face)
    if (f.kind == BcKind::Outflow) return true;
  return false;
}
bool BoundaryConditions::has_inflow() const {
  for (const auto& f : face)
    if (f.kind == BcKind::Inflow) return true;
  return false;
}

void BoundaryConditions::check() const {
  static const char* names[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
  for (int d = 0; d < 3; ++d) {
    const bool plo = at(d, 0).kind == BcKind::Periodic, phi = at(d, 1).kind == BcKind::Periodic;
    if (plo != phi)
      throw UserError(std::string("fluid.bc: ") + names[2 * d] + " and " + names[2 * d + 1] +
                      " must both be \"periodic\" or neither (a periodic direction wraps)");
    if (at(d, 1).kind == BcKind::Inflow)
      throw UserError(std::string("fluid.bc.") + names[2 * d + 1] +
                      " = \"inflow\": inflow is supported on low faces only (flow in +x/+y/+z);"
                      " put the inflow on " + names[2 * d] + " and orient the domain accordingly");
    if (at(d, 0).kind == BcKind::Outflow)
      throw UserError(std::string("fluid.bc.") + names[2 * d] +
                      " = \"outflow\": outflow is supported on high faces only (flow in +d); put"
                      " the outflow on " + names[2 * d + 1]);
  }
}

BcKind parse_bc_kind(const std::string& name) {
  if (name == "periodic") return BcKind::Periodic;
  if (name == "wall") return BcKind::Wall;
  if (name == "free-slip") return BcKind::FreeSlip;
  if (name == "inflow") return BcKind::Inflow;
  if (name == "outflow") return BcKind::Outflow;
  throw UserError("unknown boundary condition \"" + name +
                  "\" (choose periodic, wall, free-slip, inflow or outflow)");
}

std::string to_string(BcKind kind) {
  switch (kind) {
    case BcKind::Periodic: return "periodic";
    case BcKind::Wall: return "wall";
    case BcKind::FreeSlip: return "free-slip";
    case BcKind::Inflow: return "inflow";
    case BcKind::Outflow: return "outflow";
  }
  return "?";
}

InflowShape::InflowShape(const BoundaryConditions& bc, const Grid& grid, int normal_dir)
    : d1_((normal_dir + 1) % 3), d2_((normal_dir + 2) % 3), length_(grid.length) {
  const FaceBc& f = bc.at(normal_dir, 0);
  bulk_ = f.bulk_velocity;
  auto walled = [&](int d) {
    return bc.at(d, 0).kind == BcKind::Wall && bc.at(d, 1).kind == BcKind::Wall;
  };
  if (f.profile == InflowProfile::Poiseuille) {
    par1_ = walled(d1_);
    par2_ = walled(d2_);
  }
  // Mean of 6η(1-η) over n cell centres η = (j-1/2)/n is 1 + 1/(2n²): divide it out so the
  // discrete flux through the face is exactly bulk × area.
  if (par1_) scale_ /= 1.0 + 0.5 / (double(grid.n_global[d1_]) * grid.n_global[d1_]);
  if (par2_) scale_ /= 1.0 + 0.5 / (double(grid.n_global[d2_]) * grid.n_global[d2_]);
}

double InflowShape::operator()(double t1, double t2) const {
  double v = bulk_ * scale_;
  if (par1_) {
    const double e = t1 / length_[d1_];
    v *= 6.0 * e * (1.0 - e);
  }
  if (par2_) {
    const double e = t2 / length_[d2_];
    v *= 6.0 * e * (1.0 - e);
  }
  return v;
}

BoundaryUpdater::BoundaryUpdater(const BoundaryConditions& bc, const Grid& grid)
    : bc_(bc), grid_(grid) {
  for (int d = 0; d < 3; ++d)
    if (bc_.at(d, 0).kind == BcKind::Inflow) inflow_[d] = InflowShape(bc_, grid_, d);
}

void BoundaryUpdater::velocity(Velocity& vel) const { velocity_impl(vel, false); }
void BoundaryUpdater::velocity_increment(Velocity& vel) const { velocity_impl(vel, true); }

void BoundaryUpdater::velocity_impl(Velocity& vel, bool homogeneous) const {
  const double hz = homogeneous ? 0.0 : 1.0;
  for (int d = 0; d < 3; ++d) {
    if (bc_.periodic(d)) continue;
    const int n = grid_.n_local[d];
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      if (side == 0 ? !grid_.at_lo[d] : !grid_.at_hi[d]) continue;
      const FaceBc& fb = bc_.at(d, side);
      for (int c = 0; c < 3; ++c) {
        Field& f = vel[c];
        double* a = f.data();
        if (c == d) {  // normal component: boundary value on the face
          const int face = side == 0 ? 0 : n;
          switch (fb.kind) {
            case BcKind::Wall:
            case BcKind::FreeSlip:
              for_plane(f, d, face, face, [&](std::size_t ia, std::size_t, int, int) { a[ia] = 0.0; });
              if (side == 1)
                for_plane(f, d, n + 1, n - 1, [&](std::size_t ia, std::size_t ib, int, int) { a[ia] = a[ib]; });
              break;
            case BcKind::Inflow: {
              const InflowShape& shape = inflow_[d];
              for_plane(f, d, face, face, [&](std::size_t ia, std::size_t, int p, int q) {
                a[ia] = hz * shape(grid_.centre(d1, p), grid_.centre(d2, q));
              });
              break;
            }
            case BcKind::Outflow:  // zero gradient centred on the boundary face
              for_plane(f, d, n + 1, n - 1, [&](std::size_t ia, std::size_t ib, int, int) { a[ia] = a[ib]; });
              break;
            case BcKind::Periodic: break;
          }
        } else {  // tangential component: ghost half a cell outside
          const int ghost = side == 0 ? 0 : n + 1, inner = side == 0 ? 1 : n;
          switch (fb.kind) {
            case BcKind::Wall: {
              const double uw = 2.0 * hz * fb.wall_velocity[c];
              for_plane(f, d, ghost, inner, [&](std::size_t ia, std::size_t ib, int, int) { a[ia] = uw - a[ib]; });
              break;
            }
            case BcKind::Inflow:
              for_plane(f, d, ghost, inner, [&](std::size_t ia, std::size_t ib, int, int) { a[ia] = -a[ib]; });
              break;
            case BcKind::FreeSlip:
            case BcKind::Outflow:
              for_plane(f, d, ghost, inner, [&](std::size_t ia, std::size_t ib, int, int) { a[ia] = a[ib]; });
              break;
            case BcKind::Periodic: break;
          }
        }
      }
    }
  }
}

void BoundaryUpdater::pressure(Field& p) const {
  double* a = p.data();
  for (int d = 0; d < 3; ++d) {
    if (bc_.periodic(d)) continue;
    const int n = grid_.n_local[d];
    for (int side = 0; side < 2; ++side) {
      if (side == 0 ? !grid_.at_lo[d] : !grid_.at_hi[d]) continue;
      const double sign = bc_.at(d, side).kind == BcKind::Outflow ? -1.0 : 1.0;
      const int ghost = side == 0 ? 0 : n + 1, inner = side == 0 ? 1 : n;
      for_plane(p, d, ghost, inner, [&](std::size_t ia, std::size_t ib, int, int) { a[ia] = sign * a[ib]; });
    }
  }
}

}  // namespace fsi::fluid
