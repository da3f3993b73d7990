#pragma once
// The solid's state on one rank: parameters, owned + ghost particles (SoA), bonds (CSR),
// material, contact list and the ghost exchange. The physics lives elsewhere: bond_kernel
// (bond forces), contact (repulsion), integrator (velocity Verlet), diagnostics, markers.
#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

#include "fsi/config.hpp"
#include "fsi/solid/contact.hpp"
#include "fsi/solid/exchange.hpp"
#include "fsi/solid/geometry.hpp"
#include "fsi/solid/lattice.hpp"
#include "fsi/solid/pmb.hpp"

namespace fsi::solid {

struct Wall {
  Vec3 point{};
  Vec3 normal{0.0, 1.0, 0.0};  // unit, pointing into the solid side
};

struct SolidParams {
  int dimension = 3;
  bool plane_strain = false;
  double thickness = 0.0;  // m, 2D (0 = spacing)
  double spacing = 1e-3;   // m
  double horizon_factor = 3.0;
  double density = 2500.0;         // kg/m^3
  double youngs_modulus = 1e9;     // Pa
  double fracture_energy = 10.0;   // J/m^2
  double critical_stretch = 0.0;   // 0 = from G0
  bool partial_volume = false;
  bool surface_correction = false;
  bool breaking = true;
  bool morton = true;
  bool contact = false;
  double contact_stiffness = 15.0;  // × c0
  double contact_skin = 0.3;        // × spacing
  double damping = 0.0;             // 1/s
  double dt = 0.0;                  // s, 0 = automatic
  double dt_safety = 0.8;
  bool allow_unstable_dt = false;
  double blowup_velocity = 0.5;  // |v| dt / Δ_s limit
  Geometry geometry;
  std::vector<Region> regions;
  std::vector<Wall> walls;
};

// Reads [solid] and its sub-sections from a scene validated with solid_schema().
SolidParams params_from_scene(const config::Scene& scene);

// Bonds of the owned particles in compressed rows, sorted by the partner's global id (so the
// force sum has the same order on any decomposition). 10 bytes per directed bond.
struct BondList {
  std::vector<std::int64_t> row;     // n_own + 1
  std::vector<std::int32_t> nbr;     // partner, local index (owned or ghost)
  std::vector<std::uint16_t> off;    // stencil offset id: reference length |ξ| = stencil.length
  std::vector<float> w;              // weight ω (partial volume × surface correction);
                                     // > 0 breakable, < 0 no-fail, 0 broken
  std::size_t size() const { return nbr.size(); }
  double bytes_per_bond() const;
};

enum class Motion : std::uint8_t { Free = 0, Clamped = 1, Prescribed = 2 };

class SolidModel {
 public:
  SolidModel(SolidParams params, MPI_Comm comm);

  SolidParams params;
  PmbMaterial material;
  Lattice lattice;  // global reference lattice (the same on every rank)
  Stencil stencil;
  double volume = 0.0;  // particle volume (m^3)
  double dt = 0.0;      // time step in use (s)
  double dt_limit = 0.0;  // Silling–Askari limit incl. contact (s)

  MPI_Comm comm = MPI_COMM_NULL;
  int rank = 0, nranks = 1;
  IndexBlock block;  // owned global ids
  std::int32_t n_own = 0, n_local = 0;
  std::int32_t n_bond_local = 0;  // owned + bond ghosts; contact ghosts follow up to n_local
  std::vector<std::int64_t> gid;  // local -> global (n_local)
  std::vector<double> X0, Y0, Z0;  // reference positions (n_local)
  std::vector<double> x, y, z;     // current positions (n_local; ghosts exchanged)
  std::vector<double> vx, vy, vz;  // velocities (n_own)
  std::vector<double> fx, fy, fz;  // internal force density: bonds + contact (N/m^3, n_own)
  std::vector<double> ex, ey, ez;  // external force density: coupling + load regions (n_own)
  std::vector<double> damage;      // n_own
  std::vector<double> weight_total;  // Σ_j |ω| over the initial bonds (n_own)
  std::vector<Motion> motion;      // n_own
  std::vector<double> pvx, pvy, pvz;  // prescribed velocity (n_own)
  std::vector<double> bx, by, bz;     // load-region body force density (n_own)
  std::vector<std::uint8_t> marker_allowed;  // n_own: not clamped, not in a nomarker region
  std::vector<std::int32_t> face_bond;       // 6 per owned particle: bond id of ±x,±y,±z or -1
  BondList bonds;
  GhostExchange exchange;          // bond ghosts (fixed)
  GhostExchange contact_exchange;  // contact ghosts (rebuilt with the contact list)
  ContactList contact;

  double time = 0.0;
  std::int64_t step = 0;
  std::int64_t broken_bonds = 0;     // directed bonds broken on this rank
  double fracture_energy_local = 0.0;  // J, energy at s0 of the bonds broken here
  std::uint64_t bond_epoch = 1;       // incremented whenever bonds break or are restored
  bool bonds_changed = false;         // set by code that edits bond weights; folded into bond_epoch

  // Ghost positions from their owners (begin/finish: the same in two halves).
  void exchange_positions();
  void begin_exchange_positions();
  void finish_exchange_positions();
  // Silling–Askari limit: min_i √(2ρ / Σ_j (c |ω|/|ξ|) V_j [+ contact springs]), all ranks.
  double stable_dt() const;
  // Sets dt from params (refuses a user dt above the limit unless allowed).
  void choose_dt();
  std::int64_t global_broken_bonds() const;
};

}  // namespace fsi::solid
