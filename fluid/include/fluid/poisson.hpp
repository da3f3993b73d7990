#pragma once
// FFT-based solver of  (alpha + beta L) phi = f  on the staggered grid, L the discrete 7-point
// Laplacian with uniform spacing Δ. Poisson: alpha = 0, beta = 1; implicit diffusion
// (1 - a L) phi = f: alpha = 1, beta = -a (a changes per substep: pass it to solve()).
//
// Method (Schumann & Sweet 1988; CaNS): real-to-real FFTW transforms along the decomposition's
// axes a0 and a1, whose kind follows each axis' boundary pair and unknown location; modified
// wavenumbers lambda = (2 cos theta - 2)/Δ²; a tridiagonal (Thomas) solve along a2 with the
// boundary rows in the matrix (or a third transform when a2 is periodic). Plans are made once
// (FFTW_MEASURE by default); solve() allocates nothing.
//
// Boundary conditions are homogeneous (the caller folds nonzero boundary values into f) and
// act through ghost values, per axis and side:
//   Cell-centred unknown (p, or a velocity component tangential to that axis), n unknowns,
//   boundary on the face between ghost and first cell:
//     Neumann   ghost = first interior  (phi_0 = phi_1)
//     Dirichlet ghost = -first interior (phi = 0 on the face)
//     pairs and transforms: PP R2HC/HC2R, NN REDFT10/01, DD RODFT10/01, ND REDFT11, DN RODFT11
//   Face-located unknown (the velocity component normal to that axis; Field stores face i on
//   the high side of cell i, i = 1..n, so the low boundary face is the ghost index 0):
//     PP  n unknowns, R2HC/HC2R
//     DD  faces 1..n-1 unknown, faces 0 and n are on the boundary (value 0); RODFT00 (n-1).
//         The solver writes 0 into index n.
//     DN  (Dirichlet low face, Neumann high face) faces 1..n unknown, mirror ghost
//         phi_{n+1} = phi_{n-1}; RODFT01/RODFT10.
//     NN, ND on faces: not supported (UserError).
// Singular case (alpha = 0 with only Periodic/Neumann cell-centred axes): the mean of f is
// removed and the solution returned with zero mean.
#include <fftw3.h>

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fluid/decomposition.hpp"
#include "fluid/transpose.hpp"

namespace fsi::fluid {

enum class Bc { Periodic, Neumann, Dirichlet };
enum class Location { Cell, Face };

struct AxisBc {
  Bc lower = Bc::Periodic;
  Bc upper = Bc::Periodic;
  Location location = Location::Cell;
};

// Per-axis spectral data of one boundary pair and location on n cells.
struct AxisSpectrum {
  int unknowns = 0;  // n, or n-1 for face DD
  fftw_r2r_kind forward{}, backward{};
  double norm = 1.0;           // forward then backward multiplies by this
  std::vector<double> lambda;  // modified wavenumbers times Δ², size n (entries >= unknowns: 0)
};
// Throws fsi::UserError for unsupported combinations (mismatched periodic, face NN/ND).
AxisSpectrum axis_spectrum(int n, const AxisBc& bc);

// FFTW planner wisdom: the plans FFTW_MEASURE chose. FFTW_MEASURE picks plans by timing, so two
// runs may round differently; loading the wisdom a run saved (per rank) before making the solvers
// gives the same plans again, hence bitwise-identical solves on restart. (FFTW_ESTIMATE is
// deterministic but ~10x slower for the strided transforms here.)
bool load_fftw_wisdom(const std::string& path);  // false when the file is absent or unreadable
void save_fftw_wisdom(const std::string& path);  // throws fsi::UserError when it cannot write

class PoissonSolver {
 public:
  // bc per axis x, y, z must agree with decomp.periodic(); spacing Δ in m.
  // fftw_flags: FFTW_MEASURE (default, plans take a few seconds at 128x64x64) or FFTW_ESTIMATE.
  PoissonSolver(const Decomposition& decomp, const std::array<AxisBc, 3>& bc, double spacing,
                unsigned fftw_flags = FFTW_MEASURE);
  ~PoissonSolver();
  PoissonSolver(const PoissonSolver&) = delete;
  PoissonSolver& operator=(const PoissonSolver&) = delete;

  // In place on the home pencil without ghosts (x fastest, decomp.home().size() doubles).
  void solve(std::span<double> f_to_phi, double alpha, double beta);
  // In place on the interior of a ghosted array: interior point (i, j, k), 0-based, at
  // interior[i + sy j + sz k]; n must equal decomp.home().n. Ghosts untouched.
  void solve(double* interior, std::size_t sy, std::size_t sz, const Int3& n, double alpha,
             double beta);
  // In place on the interior of a fluid::Field (or any type with its interface).
  template <class FieldT>
  requires requires(FieldT& f) {
    f.stride_y();
    f.stride_z();
    f.index(1, 1, 1);
  }
  void solve(FieldT& f, double alpha, double beta) {
    solve(f.data() + f.index(1, 1, 1), f.stride_y(), f.stride_z(), Int3{f.nx(), f.ny(), f.nz()},
          alpha, beta);
  }
  template <class FieldT>
  void solve_poisson(FieldT& f_to_phi) {
    solve(f_to_phi, 0.0, 1.0);
  }
  template <class FieldT>
  void solve_helmholtz(FieldT& f_to_phi, double a) {
    solve(f_to_phi, 1.0, -a);
  }

  const std::array<AxisBc, 3>& bc() const { return bc_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::array<AxisBc, 3> bc_;
};

}  // namespace fsi::fluid
