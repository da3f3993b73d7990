#pragma once
// The tridiagonal part of the FFT Poisson/Helmholtz solver: the discrete second-difference
// rows (times Δ²) of one axis with its boundary pair, and a Thomas solve of many independent
// lines at once, vectorised across the contiguous `inner` index (no pivoting: the matrices
// are diagonally dominant except for the singular zero mode, handled separately).
#include <cstddef>
#include <span>
#include <vector>

#include "fluid/poisson.hpp"

namespace fsi::fluid {

// Rows j = 0..m-1 of Δ² L along one non-periodic axis of n cells: sub[j] phi_{j-1} +
// diag[j] phi_j + sup[j] phi_{j+1}, ghost rules of poisson.hpp folded in (m = unknowns).
struct TridiagonalRows {
  std::vector<double> sub, diag, sup;
  int size() const { return int(diag.size()); }
  // True when the rows of L alone are singular (cell-centred Neumann-Neumann).
  bool singular = false;
};
TridiagonalRows tridiagonal_rows(int n, const AxisBc& bc);

// Solves, for every line p in [0, inner), (alpha + beta (rows + shift[p])) x = rhs along the
// strided axis: x[j * inner + p], j = 0..rows.size()-1, in place. `pivot` has
// rows.size() * inner doubles of scratch.
void thomas_lines(const TridiagonalRows& rows, double alpha, double beta,
                  std::span<const double> shift, double* x, std::size_t inner,
                  std::span<double> pivot);

// The singular zero mode (alpha = 0, shift = 0, Neumann-Neumann rows): removes the mean of
// the right-hand side, pins the last unknown, solves, and returns the zero-mean solution.
// `x` strided by `inner`; `line` and `pivot` scratch of at least rows.size() doubles.
void solve_singular_line(const TridiagonalRows& rows, double beta, double* x, std::size_t inner,
                         std::span<double> line, std::span<double> pivot);

}  // namespace fsi::fluid
