// Tridiagonal rows per boundary pair and the vectorised Thomas algorithm.
#include "fluid/poisson_lines.hpp"

#include "fsi/error.hpp"

namespace fsi::fluid {

TridiagonalRows tridiagonal_rows(int n, const AxisBc& bc) {
  if (bc.lower == Bc::Periodic || bc.upper == Bc::Periodic)
    throw UserError("fluid Poisson: a periodic axis has no tridiagonal rows (internal misuse)");
  TridiagonalRows r;
  int m = n;
  if (bc.location == Location::Face) {
    if (bc.lower != Bc::Dirichlet)
      throw UserError(
          "fluid Poisson: a face-located unknown with a Neumann low side is not "
          "supported; use Dirichlet-Dirichlet or Dirichlet-Neumann");
    if (bc.upper == Bc::Dirichlet) m = n - 1;
  }
  if (m < 1) throw UserError("fluid Poisson: too few cells along a wall-bounded axis");
  r.sub.assign(std::size_t(m), 1.0);
  r.diag.assign(std::size_t(m), -2.0);
  r.sup.assign(std::size_t(m), 1.0);
  r.sub[0] = 0.0;
  r.sup[std::size_t(m - 1)] = 0.0;
  if (bc.location == Location::Cell) {
    // Ghost = +first (Neumann) or -first (Dirichlet on the face).
    r.diag[0] += bc.lower == Bc::Neumann ? 1.0 : -1.0;
    r.diag[std::size_t(m - 1)] += bc.upper == Bc::Neumann ? 1.0 : -1.0;
    if (m == 1 && bc.lower == Bc::Neumann && bc.upper == Bc::Neumann) r.diag[0] = 0.0;
    r.singular = bc.lower == Bc::Neumann && bc.upper == Bc::Neumann;
  } else if (bc.upper == Bc::Neumann) {
    // Face DN: mirror ghost phi_{n+1} = phi_{n-1} doubles the sub-diagonal of the last row.
    if (m >= 2) r.sub[std::size_t(m - 1)] = 2.0;
  }
  return r;
}

void thomas_lines(const TridiagonalRows& rows, double alpha, double beta,
                  std::span<const double> shift, double* x, std::size_t inner,
                  std::span<double> pivot) {
  const int m = rows.size();
  double* cp = pivot.data();
  const double* ls = shift.data();
  {
    const double b0 = rows.diag[0], c0 = beta * rows.sup[0];
    for (std::size_t p = 0; p < inner; ++p) {
      const double inv = 1.0 / (alpha + beta * (b0 + ls[p]));
      cp[p] = c0 * inv;
      x[p] *= inv;
    }
  }
  for (int j = 1; j < m; ++j) {
    const double a = beta * rows.sub[std::size_t(j)];
    const double b = rows.diag[std::size_t(j)];
    const double c = beta * rows.sup[std::size_t(j)];
    double* xj = x + std::size_t(j) * inner;
    const double* xm = xj - inner;
    double* cj = cp + std::size_t(j) * inner;
    const double* cm = cj - inner;
    for (std::size_t p = 0; p < inner; ++p) {
      const double inv = 1.0 / (alpha + beta * (b + ls[p]) - a * cm[p]);
      cj[p] = c * inv;
      xj[p] = (xj[p] - a * xm[p]) * inv;
    }
  }
  for (int j = m - 2; j >= 0; --j) {
    double* xj = x + std::size_t(j) * inner;
    const double* xp = xj + inner;
    const double* cj = cp + std::size_t(j) * inner;
    for (std::size_t p = 0; p < inner; ++p) xj[p] -= cj[p] * xp[p];
  }
}

void solve_singular_line(const TridiagonalRows& rows, double beta, double* x, std::size_t inner,
                         std::span<double> line, std::span<double> pivot) {
  const std::size_t m = std::size_t(rows.size());
  double mean = 0.0;
  for (std::size_t j = 0; j < m; ++j) mean += x[j * inner];
  mean /= double(m);
  // Compatibility: the left null vector of the Neumann-Neumann rows is constant.
  for (std::size_t j = 0; j < m; ++j) line[j] = x[j * inner] - mean;
  // Pin phi_{m-1} = 0 and drop the last (dependent) equation: Thomas on rows 0..m-2.
  const std::size_t mm = m - 1;
  double c_prev = 0.0;
  for (std::size_t j = 0; j < mm; ++j) {
    const double a = j == 0 ? 0.0 : beta * rows.sub[j];
    const double inv = 1.0 / (beta * rows.diag[j] - a * c_prev);
    pivot[j] = j + 1 < mm ? beta * rows.sup[j] * inv : 0.0;
    line[j] = (line[j] - (j == 0 ? 0.0 : a * line[j - 1])) * inv;
    c_prev = pivot[j];
  }
  for (std::size_t j = mm; j-- > 1;) line[j - 1] -= pivot[j - 1] * line[j];
  line[mm] = 0.0;
  mean = 0.0;
  for (std::size_t j = 0; j < m; ++j) mean += line[j];
  mean /= double(m);
  for (std::size_t j = 0; j < m; ++j) x[j * inner] = line[j] - mean;
}

}  // namespace fsi::fluid
