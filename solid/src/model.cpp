#include "fsi/solid/model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fsi/error.hpp"
#include "fsi/solid/stability.hpp"
#include "fsi/solid/surface_correction.hpp"

namespace fsi::solid {

double BondList::bytes_per_bond() const {
  const double per = sizeof(std::int32_t) + sizeof(std::uint16_t) + sizeof(float);
  return per + double(row.size() * sizeof(std::int64_t)) / double(std::max<std::size_t>(size(), 1));
}

namespace {
bool in_region(const SolidParams& p, Region::Kind kind, const Vec3& X) {
  for (const auto& r : p.regions)
    if (r.kind == kind && r.shape.contains(X)) return true;
  return false;
}
}  // namespace

SolidModel::SolidModel(SolidParams prm, MPI_Comm c) : params(std::move(prm)), comm(c) {
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &nranks);
  const auto& p = params;
  const double horizon = p.horizon_factor * p.spacing;
  const double thickness = p.thickness > 0.0 ? p.thickness : p.spacing;
  material = PmbMaterial::make(p.dimension, p.plane_strain, thickness, p.youngs_modulus, p.fracture_energy,
                               p.critical_stretch, horizon, p.density);
  volume = p.dimension == 3 ? p.spacing * p.spacing * p.spacing : p.spacing * p.spacing * thickness;
  lattice = make_lattice(p.geometry, p.spacing, p.dimension, p.morton);
  stencil = make_stencil(p.spacing, p.horizon_factor, p.dimension, p.partial_volume);
  const std::int64_t N = std::int64_t(lattice.size());
  if (N < nranks) throw UserError("solid: fewer particles than ranks");
  if (N >= (std::int64_t(1) << 31)) throw UserError("solid: more than 2^31 particles");
  block = IndexBlock::of_rank(N, rank, nranks);
  n_own = std::int32_t(block.count);

  // Partners of each owned particle, sorted by global id.
  std::vector<std::pair<std::int64_t, std::uint16_t>> pairs;
  std::vector<std::int64_t> row_g(1, 0);
  std::vector<std::int64_t> nbr_g;
  std::vector<std::uint16_t> off_g;
  for (std::int64_t g = block.first; g < block.first + block.count; ++g) {
    const auto& n = lattice.index[std::size_t(g)];
    pairs.clear();
    for (std::size_t o = 0; o < stencil.size(); ++o) {
      const auto& d = stencil.offset[o];
      const std::int64_t q = lattice.at(n[0] + d[0], n[1] + d[1], n[2] + d[2]);
      if (q >= 0) pairs.emplace_back(q, std::uint16_t(o));
    }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [q, o] : pairs) {
      nbr_g.push_back(q);
      off_g.push_back(o);
    }
    row_g.push_back(std::int64_t(nbr_g.size()));
  }
  // Ghosts: off-rank partners in global-id order.
  std::vector<std::int64_t> ghosts;
  for (auto q : nbr_g)
    if (q < block.first || q >= block.first + block.count) ghosts.push_back(q);
  std::sort(ghosts.begin(), ghosts.end());
  ghosts.erase(std::unique(ghosts.begin(), ghosts.end()), ghosts.end());
  n_local = n_own + std::int32_t(ghosts.size());
  n_bond_local = n_local;
  auto local_of = [&](std::int64_t q) -> std::int32_t {
    if (q >= block.first && q < block.first + block.count) return std::int32_t(q - block.first);
    return n_own + std::int32_t(std::lower_bound(ghosts.begin(), ghosts.end(), q) - ghosts.begin());
  };
  gid.resize(std::size_t(n_local));
  for (std::int32_t i = 0; i < n_own; ++i) gid[std::size_t(i)] = block.first + i;
  for (std::size_t k = 0; k < ghosts.size(); ++k) gid[std::size_t(n_own) + k] = ghosts[k];

  // Exchange lists.
  std::vector<GhostExchange::Peer> peers;
  for (std::size_t k = 0; k < ghosts.size(); ++k) {
    const int q = IndexBlock::owner(ghosts[k], N, nranks);
    if (peers.empty() || peers.back().rank != q) {
      peers.push_back({});
      peers.back().rank = q;
      peers.back().recv_first = n_own + std::int32_t(k);
    }
    ++peers.back().recv_count;
  }
  for (std::int32_t i = 0; i < n_own; ++i)
    for (std::int64_t b = row_g[std::size_t(i)]; b < row_g[std::size_t(i) + 1]; ++b) {
      const std::int64_t q = nbr_g[std::size_t(b)];
      if (q >= block.first && q < block.first + block.count) continue;
      const int r = IndexBlock::owner(q, N, nranks);
      auto peer = std::find_if(peers.begin(), peers.end(), [&](auto& pp) { return pp.rank == r; });
      if (peer->send.empty() || peer->send.back() != i) peer->send.push_back(i);
    }
  exchange = GhostExchange(comm, n_own, ghosts, std::move(peers));

  // Positions.
  const auto nl = std::size_t(n_local), no = std::size_t(n_own);
  X0.resize(nl);
  Y0.resize(nl);
  Z0.resize(nl);
  for (std::size_t i = 0; i < nl; ++i) {
    const auto g = std::size_t(gid[i]);
    X0[i] = lattice.x[g];
    Y0[i] = lattice.y[g];
    Z0[i] = lattice.z[g];
  }
  x = X0;
  y = Y0;
  z = Z0;
  for (auto* v : {&vx, &vy, &vz, &fx, &fy, &fz, &ex, &ey, &ez, &damage, &pvx, &pvy, &pvz, &bx, &by, &bz, &solved_ex,
                  &solved_ey, &solved_ez})
    v->assign(no, 0.0);
  motion.assign(no, Motion::Free);
  marker_allowed.assign(no, 1);
  for (std::size_t i = 0; i < no; ++i) {
    const Vec3 X{X0[i], Y0[i], Z0[i]};
    for (const auto& r : p.regions) {
      if (!r.shape.contains(X)) continue;
      switch (r.kind) {
        case Region::Kind::Clamp:
          motion[i] = Motion::Clamped;
          marker_allowed[i] = 0;
          break;
        case Region::Kind::Velocity:
          if (motion[i] == Motion::Free) {
            motion[i] = Motion::Prescribed;
            pvx[i] = r.velocity[0];
            pvy[i] = r.velocity[1];
            pvz[i] = r.velocity[2];
            vx[i] = pvx[i];
            vy[i] = pvy[i];
            vz[i] = pvz[i];
          }
          break;
        case Region::Kind::Load:
          bx[i] += r.force_density[0];
          by[i] += r.force_density[1];
          bz[i] += r.force_density[2];
          break;
        case Region::Kind::NoMarker:
          marker_allowed[i] = 0;
          break;
        case Region::Kind::NoFail:
          break;
      }
    }
  }

  // Bonds: local partner index, stencil offset, weight (partial volume × surface correction),
  // negative for no-fail bonds (either end in a nofail region).
  std::vector<std::uint8_t> nofail(nl, 0);
  bool any_nofail = false;
  for (const auto& r : p.regions) any_nofail |= r.kind == Region::Kind::NoFail;
  if (any_nofail)
    for (std::size_t i = 0; i < nl; ++i) nofail[i] = in_region(p, Region::Kind::NoFail, {X0[i], Y0[i], Z0[i]});
  std::vector<double> corr;  // 3 per local particle
  if (p.surface_correction) corr = surface_correction_factors(lattice, stencil, gid);
  bonds.row = row_g;
  bonds.nbr.resize(nbr_g.size());
  bonds.off = off_g;
  bonds.w.resize(nbr_g.size());
  weight_total.assign(no, 0.0);
  face_bond.assign(6 * no, -1);
  for (std::size_t i = 0; i < no; ++i)
    for (auto b = std::size_t(bonds.row[i]); b < std::size_t(bonds.row[i + 1]); ++b) {
      const std::int32_t j = local_of(nbr_g[b]);
      bonds.nbr[b] = j;
      const auto o = bonds.off[b];
      double w = stencil.weight[o];
      if (!corr.empty()) w *= bond_correction(corr, i, std::size_t(j), stencil.offset[o]);
      if (nofail[i] || nofail[std::size_t(j)]) w = -w;
      bonds.w[b] = float(w);
      weight_total[i] += std::abs(double(bonds.w[b]));
      const auto& d = stencil.offset[o];
      if (std::abs(d[0]) + std::abs(d[1]) + std::abs(d[2]) == 1) {
        const int axis = d[0] != 0 ? 0 : d[1] != 0 ? 1 : 2;
        const int sign = (d[0] + d[1] + d[2]) > 0 ? 0 : 1;
        face_bond[6 * i + std::size_t(2 * axis + sign)] = std::int32_t(b);
      }
    }
  choose_dt();
}

void SolidModel::exchange_positions() {
  begin_exchange_positions();
  finish_exchange_positions();
}

void SolidModel::begin_exchange_positions() {
  double* arrays[3] = {x.data(), y.data(), z.data()};
  exchange.begin(arrays);
  contact_exchange.begin(arrays);
}

void SolidModel::finish_exchange_positions() {
  double* arrays[3] = {x.data(), y.data(), z.data()};
  exchange.finish(arrays);
  contact_exchange.finish(arrays);
}

double SolidModel::stable_dt() const {
  double stiff_max = 0.0;
  const double contact_spring =
      params.contact ? kContactSprings * contact_stiffness(*this) * volume / material.horizon : 0.0;
  for (std::size_t i = 0; i < std::size_t(n_own); ++i) {
    double sum = 0.0;
    for (auto b = std::size_t(bonds.row[i]); b < std::size_t(bonds.row[i + 1]); ++b)
      sum += material.c * std::abs(double(bonds.w[b])) * volume * stencil.inv_length[bonds.off[b]];
    stiff_max = std::max(stiff_max, sum + contact_spring);
  }
  double global = 0.0;
  MPI_Allreduce(&stiff_max, &global, 1, MPI_DOUBLE, MPI_MAX, comm);
  if (global <= 0.0) throw UserError("solid: no bonds (horizon smaller than the spacing?)");
  return std::sqrt(2.0 * material.density / global);
}

double SolidModel::power_iteration_dt(int iterations) {
  double lambda = bond_operator_lambda_max(*this, stiff_mode, iterations, false);
  if (params.contact)  // Gershgorin bound of the contact springs (stability.hpp)
    lambda += 2.0 * kContactSprings * contact_stiffness(*this) * volume / material.horizon / material.density;
  if (!(lambda > 0.0)) return dt_silling_askari;  // no free particle with a bond: nothing to resolve
  return round_down_20_bits(2.0 / std::sqrt(lambda));
}

void SolidModel::choose_dt() {
  std::int64_t nb = std::int64_t(bonds.size());
  MPI_Allreduce(&nb, &n_bonds_global, 1, MPI_INT64_T, MPI_SUM, comm);
  dt_silling_askari = stable_dt();
  dt_limit = params.silling_askari_dt ? dt_silling_askari : power_iteration_dt(params.dt_power_iterations);
  dt_break_level = 0;
  if (params.dt > 0.0) {
    if (params.dt > dt_limit && !params.allow_unstable_dt) {
      std::ostringstream msg;
      msg << "solid.dt = " << params.dt << " s exceeds the stable limit " << dt_limit << " s ("
          << (params.silling_askari_dt ? "Silling–Askari" : "2/ω_max of the bond operator")
          << "); lower it, set dt = 0 for automatic, or set allow_unstable_dt = true";
      throw UserError(msg.str());
    }
    dt = params.dt;
  } else {
    if (params.dt_safety > 1.0 && !params.allow_unstable_dt)
      throw UserError("solid.dt_safety > 1 exceeds the stable limit; set allow_unstable_dt = true to force it");
    dt = params.dt_safety * dt_limit;
  }
}

bool SolidModel::refresh_stable_dt() {
  if (params.silling_askari_dt || params.quasi_static || !params.breaking) return false;
  const std::int64_t broken = global_broken_bonds();
  const double first = 0.01 * double(n_bonds_global);
  const std::int32_t level =
      double(broken) < first ? 0 : 1 + std::int32_t(std::floor(std::log2(double(broken) / first)));
  if (level <= dt_break_level) return false;
  dt_break_level = level;
  const double limit = power_iteration_dt(params.dt_power_iterations);
  if (!(limit > dt_limit)) return false;
  const double old = dt;
  dt_limit = limit;
  if (params.dt <= 0.0) dt = params.dt_safety * dt_limit;
  return dt != old;
}

std::int64_t SolidModel::global_broken_bonds() const {
  std::int64_t g = 0;
  MPI_Allreduce(&broken_bonds, &g, 1, MPI_INT64_T, MPI_SUM, comm);
  return g;
}

}  // namespace fsi::solid

namespace fsi::solid {
namespace {
std::int64_t global_count(const std::vector<Motion>& motion, Motion kind, MPI_Comm comm) {
  std::int64_t n = 0, g = 0;
  for (auto mo : motion) n += mo == kind ? 1 : 0;
  MPI_Allreduce(&n, &g, 1, MPI_INT64_T, MPI_SUM, comm);
  return g;
}
}  // namespace

std::int64_t SolidModel::global_eroded_particles() const { return global_count(motion, Motion::Eroded, comm); }
std::int64_t SolidModel::global_fragment_particles() const { return global_count(motion, Motion::Fragment, comm); }
}  // namespace fsi::solid
