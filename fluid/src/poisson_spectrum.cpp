// Transform kinds, normalisation and modified wavenumbers per boundary pair and location
// (Schumann & Sweet 1988; FFTW manual §4.8 "What FFTW Really Computes").
#include <cmath>
#include <numbers>

#include "fluid/poisson.hpp"
#include "fsi/error.hpp"

namespace fsi::fluid {

AxisSpectrum axis_spectrum(int n, const AxisBc& bc) {
  const bool lp = bc.lower == Bc::Periodic, up = bc.upper == Bc::Periodic;
  if (lp != up)
    throw UserError(
        "fluid Poisson: an axis is periodic on one side only; make both sides "
        "periodic or neither");
  if (n < 1) throw UserError("fluid Poisson: an axis needs at least one cell");
  constexpr double pi = std::numbers::pi;
  AxisSpectrum s;
  s.unknowns = n;
  s.lambda.assign(std::size_t(n), 0.0);
  // theta(m) per mode m = 0..unknowns-1; lambda Δ² = 2 cos(theta) - 2.
  auto fill = [&](auto theta) {
    for (int m = 0; m < s.unknowns; ++m) s.lambda[std::size_t(m)] = 2.0 * std::cos(theta(m)) - 2.0;
  };
  const bool face = bc.location == Location::Face;
  const Bc lo = bc.lower, hi = bc.upper;
  if (lp) {
    // Halfcomplex order r0, r1, ..., r_{n/2}, i_{(n+1)/2-1}, ..., i1: index m has wavenumber
    // min(m, n - m); real and imaginary parts share the eigenvalue.
    s.forward = FFTW_R2HC;
    s.backward = FFTW_HC2R;
    s.norm = n;
    fill([&](int m) { return 2.0 * pi * std::min(m, n - m) / n; });
  } else if (!face) {
    s.norm = 2.0 * n;
    if (lo == Bc::Neumann && hi == Bc::Neumann) {
      s.forward = FFTW_REDFT10;
      s.backward = FFTW_REDFT01;
      fill([&](int m) { return pi * m / n; });
    } else if (lo == Bc::Dirichlet && hi == Bc::Dirichlet) {
      s.forward = FFTW_RODFT10;
      s.backward = FFTW_RODFT01;
      fill([&](int m) { return pi * (m + 1) / n; });
    } else if (lo == Bc::Neumann) {
      s.forward = s.backward = FFTW_REDFT11;
      fill([&](int m) { return pi * (2 * m + 1) / (2.0 * n); });
    } else {
      s.forward = s.backward = FFTW_RODFT11;
      fill([&](int m) { return pi * (2 * m + 1) / (2.0 * n); });
    }
  } else {
    if (lo != Bc::Dirichlet)
      throw UserError(
          "fluid Poisson: a face-located unknown with a Neumann low side is not "
          "supported; use Dirichlet-Dirichlet or Dirichlet-Neumann");
    s.norm = 2.0 * n;
    if (hi == Bc::Dirichlet) {
      if (n < 2) throw UserError("fluid Poisson: face Dirichlet-Dirichlet needs at least 2 cells");
      s.unknowns = n - 1;  // faces 1..n-1; faces 0 and n are on the boundary
      s.forward = s.backward = FFTW_RODFT00;
      fill([&](int m) { return pi * (m + 1) / n; });
      s.lambda[std::size_t(n - 1)] = -4.0;  // excluded entry (kept zero): any nonzero value
    } else {
      // Faces 1..n, mirror ghost at face n: synthesis sin(pi (m + 1/2) j / n), j = 1..n.
      s.forward = FFTW_RODFT01;
      s.backward = FFTW_RODFT10;
      fill([&](int m) { return pi * (2 * m + 1) / (2.0 * n); });
    }
  }
  return s;
}

}  // namespace fsi::fluid
