// FFT Poisson/Helmholtz solver: transforms along a0 (home pencil) and a1 (stage 1), lines
// along a2 (stage 2), then back. Buffers and plans are made here once.
#include "fluid/poisson.hpp"

#include <algorithm>
#include <cstring>

#include "fluid/poisson_lines.hpp"
#include "fsi/error.hpp"

namespace fsi::fluid {

namespace {

struct FftwFree {
  void operator()(double* p) const { fftw_free(p); }
};
using FftwBuffer = std::unique_ptr<double[], FftwFree>;

struct PlanDeleter {
  void operator()(fftw_plan_s* p) const { fftw_destroy_plan(p); }
};
using Plan = std::unique_ptr<fftw_plan_s, PlanDeleter>;

Int3 strides(const Extent& e) { return {1, e.n[0], e.n[0] * e.n[1]}; }

// In-place r2r plan along `axis` of the x-fastest array `data` with extents `e`, over the
// first `length` entries of that axis.
Plan make_plan(double* data, const Extent& e, int axis, int length, fftw_r2r_kind kind,
               unsigned flags) {
  const Int3 st = strides(e);
  fftw_iodim dim{length, st[std::size_t(axis)], st[std::size_t(axis)]};
  fftw_iodim many[2];
  int h = 0;
  for (int b = 0; b < 3; ++b) {
    if (b == axis) continue;
    many[h++] = fftw_iodim{e.n[std::size_t(b)], st[std::size_t(b)], st[std::size_t(b)]};
  }
  fftw_plan p = fftw_plan_guru_r2r(1, &dim, 2, many, data, data, &kind, flags);
  if (!p) throw UserError("fluid Poisson: FFTW could not make a plan");
  return Plan(p);
}

}  // namespace

struct PoissonSolver::Impl {
  const Decomposition& dec;
  Transpose t01, t12;
  Int3 order;
  double inv_dx2;
  std::array<AxisSpectrum, 3> spec;  // per axis (spec of a2 used only when a2 is periodic)
  bool tri_periodic;
  TridiagonalRows rows;  // along a2 when not periodic
  double scale = 1.0;    // 1 / (product of the transform norms)
  FftwBuffer buf_a, buf_b;
  double* p0 = nullptr;
  double* p1 = nullptr;
  double* p2 = nullptr;
  Plan fwd0, bwd0, fwd1, bwd1, fwd2, bwd2;
  std::size_t inner = 1, outer = 1;  // stage-2 line layout around a2
  int ntri = 0;
  std::vector<double> lam_sum;  // (lambda_a0 + lambda_a1) Δ² per stage-2 line
  std::vector<double> lam_tri;  // lambda_a2 Δ² per a2 mode (periodic a2)
  std::vector<double> pivot;
  std::vector<double> line;
  bool has_zero_line = false;        // this rank holds the (0, 0) mode of a0, a1
  bool zero_mode_candidate = false;  // every axis Periodic or cell Neumann-Neumann
  std::vector<int> face_dd_axes;

  Impl(const Decomposition& d, const std::array<AxisBc, 3>& bc, double spacing, unsigned flags)
      : dec(d), t01(d, 0), t12(d, 1), order(d.order()), inv_dx2(1.0 / (spacing * spacing)) {
    for (int a = 0; a < 3; ++a) {
      spec[std::size_t(a)] = axis_spectrum(d.cells()[std::size_t(a)], bc[std::size_t(a)]);
      const bool p = bc[std::size_t(a)].lower == Bc::Periodic;
      if (p != d.periodic()[std::size_t(a)])
        throw UserError(
            "fluid Poisson: boundary conditions disagree with the decomposition's "
            "periodic flags");
      if (bc[std::size_t(a)].location == Location::Face && !p &&
          bc[std::size_t(a)].upper == Bc::Dirichlet)
        face_dd_axes.push_back(a);
    }
    const int a0 = order[0], a1 = order[1], a2 = order[2];
    tri_periodic = bc[std::size_t(a2)].lower == Bc::Periodic;
    if (!tri_periodic) rows = tridiagonal_rows(d.cells()[std::size_t(a2)], bc[std::size_t(a2)]);
    scale = 1.0 / (spec[std::size_t(a0)].norm * spec[std::size_t(a1)].norm *
                   (tri_periodic ? spec[std::size_t(a2)].norm : 1.0));
    zero_mode_candidate = spec[std::size_t(a0)].lambda[0] == 0.0 &&
                          spec[std::size_t(a1)].lambda[0] == 0.0 &&
                          (tri_periodic ? spec[std::size_t(a2)].lambda[0] == 0.0 : rows.singular);

    std::size_t cap = 0;
    for (int s = 0; s < 3; ++s) cap = std::max(cap, d.pencil(s).size());
    buf_a.reset(fftw_alloc_real(cap));
    buf_b.reset(fftw_alloc_real(cap));
    p0 = buf_a.get();
    p1 = t01.trivial() ? p0 : buf_b.get();
    p2 = t12.trivial() ? p1 : (p1 == buf_a.get() ? buf_b.get() : buf_a.get());

    const Extent& e0 = d.pencil(0);
    const Extent& e1 = d.pencil(1);
    const Extent& e2 = d.pencil(2);
    const AxisSpectrum& s0 = spec[std::size_t(a0)];
    const AxisSpectrum& s1 = spec[std::size_t(a1)];
    fwd0 = make_plan(p0, e0, a0, s0.unknowns, s0.forward, flags);
    bwd0 = make_plan(p0, e0, a0, s0.unknowns, s0.backward, flags);
    fwd1 = make_plan(p1, e1, a1, s1.unknowns, s1.forward, flags);
    bwd1 = make_plan(p1, e1, a1, s1.unknowns, s1.backward, flags);
    if (tri_periodic) {
      const AxisSpectrum& s2 = spec[std::size_t(a2)];
      fwd2 = make_plan(p2, e2, a2, s2.unknowns, s2.forward, flags);
      bwd2 = make_plan(p2, e2, a2, s2.unknowns, s2.backward, flags);
      lam_tri = s2.lambda;
    }

    // Stage-2 lines: x[(o * ntri + j) * inner + p].
    ntri = e2.n[std::size_t(a2)];
    for (int b = 0; b < a2; ++b) inner *= std::size_t(e2.n[std::size_t(b)]);
    for (int b = a2 + 1; b < 3; ++b) outer *= std::size_t(e2.n[std::size_t(b)]);
    lam_sum.assign(inner * outer, 0.0);
    const Int3 st = strides(e2);
    for (int k = 0; k < e2.n[2]; ++k)
      for (int j = 0; j < e2.n[1]; ++j)
        for (int i = 0; i < e2.n[0]; ++i) {
          const Int3 idx{i, j, k};
          if (idx[std::size_t(a2)] != 0) continue;
          const std::size_t lin =
              std::size_t(i) * st[0] + std::size_t(j) * st[1] + std::size_t(k) * st[2];
          // lin = o * ntri * inner + p with the a2 index 0.
          const std::size_t o = lin / (std::size_t(ntri) * inner), p = lin % inner;
          lam_sum[o * inner + p] =
              s0.lambda[std::size_t(e2.lo[std::size_t(a0)] + idx[std::size_t(a0)])] +
              s1.lambda[std::size_t(e2.lo[std::size_t(a1)] + idx[std::size_t(a1)])];
        }
    has_zero_line =
        zero_mode_candidate && e2.lo[std::size_t(a0)] == 0 && e2.lo[std::size_t(a1)] == 0;
    if (!tri_periodic) pivot.assign(std::size_t(rows.size()) * inner, 0.0);
    line.assign(std::size_t(ntri), 0.0);
  }

  // Calls set(i, j, k) on the boundary-face entries (global index n-1) of face
  // Dirichlet-Dirichlet axes in the home pencil: one plane per such axis.
  template <class Set>
  void for_excluded(Set&& set) const {
    const Extent& e = dec.home();
    for (int a : face_dd_axes) {
      const int last = dec.cells()[std::size_t(a)] - 1;
      if (e.lo[std::size_t(a)] + e.n[std::size_t(a)] - 1 != last) continue;
      Int3 hi = e.n, lo{0, 0, 0};
      lo[std::size_t(a)] = last - e.lo[std::size_t(a)];
      hi[std::size_t(a)] = lo[std::size_t(a)] + 1;
      for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j)
          for (int i = lo[0]; i < hi[0]; ++i) set(i, j, k);
    }
  }

  void run(double alpha, double beta) {
    fftw_execute(fwd0.get());
    t01.forward(p0, p1);
    fftw_execute(fwd1.get());
    t12.forward(p1, p2);
    const double b = beta * inv_dx2;
    const bool singular = alpha == 0.0 && zero_mode_candidate;
    if (tri_periodic) {
      fftw_execute(fwd2.get());
      for (std::size_t o = 0; o < outer; ++o)
        for (int j = 0; j < ntri; ++j) {
          double* x = p2 + (o * std::size_t(ntri) + std::size_t(j)) * inner;
          const double* ls = lam_sum.data() + o * inner;
          const double lt = lam_tri[std::size_t(j)];
          for (std::size_t p = 0; p < inner; ++p) {
            const double den = alpha + b * (ls[p] + lt);
            x[p] = den != 0.0 ? x[p] / den : 0.0;  // zero mode: zero mean
          }
        }
      if (singular && has_zero_line) p2[0] = 0.0;
      fftw_execute(bwd2.get());
    } else {
      // Keep the singular line's right-hand side: the batched sweep divides by ~0 there.
      if (singular && has_zero_line)
        for (int j = 0; j < rows.size(); ++j) line[std::size_t(j)] = p2[std::size_t(j) * inner];
      for (std::size_t o = 0; o < outer; ++o)
        thomas_lines(rows, alpha, b, std::span<const double>(lam_sum.data() + o * inner, inner),
                     p2 + o * std::size_t(ntri) * inner, inner, pivot);
      if (singular && has_zero_line) {
        for (int j = 0; j < rows.size(); ++j) p2[std::size_t(j) * inner] = line[std::size_t(j)];
        solve_singular_line(rows, b, p2, inner, line, pivot);
      }
    }
    t12.backward(p2, p1);
    fftw_execute(bwd1.get());
    t01.backward(p1, p0);
    fftw_execute(bwd0.get());
  }
};

PoissonSolver::PoissonSolver(const Decomposition& decomp, const std::array<AxisBc, 3>& bc,
                             double spacing, unsigned fftw_flags)
    : impl_(std::make_unique<Impl>(decomp, bc, spacing, fftw_flags)), bc_(bc) {}

PoissonSolver::~PoissonSolver() = default;

void PoissonSolver::solve(std::span<double> f_to_phi, double alpha, double beta) {
  Impl& s = *impl_;
  const Extent& e = s.dec.home();
  if (f_to_phi.size() != e.size())
    throw UserError("fluid Poisson: array size does not match the home pencil");
  const double scale = s.scale;
  for (std::size_t q = 0; q < e.size(); ++q) s.p0[q] = f_to_phi[q] * scale;
  const std::size_t sy = std::size_t(e.n[0]), sz = sy * std::size_t(e.n[1]);
  s.for_excluded([&](int i, int j, int k) { s.p0[std::size_t(i) + sy * j + sz * k] = 0.0; });
  s.run(alpha, beta);
  std::memcpy(f_to_phi.data(), s.p0, e.size() * sizeof(double));
  s.for_excluded([&](int i, int j, int k) { f_to_phi[std::size_t(i) + sy * j + sz * k] = 0.0; });
}

void PoissonSolver::solve(double* interior, std::size_t sy_f, std::size_t sz_f, const Int3& n,
                          double alpha, double beta) {
  Impl& s = *impl_;
  const Extent& e = s.dec.home();
  if (n != e.n) throw UserError("fluid Poisson: field shape does not match the home pencil");
  const double scale = s.scale;
  const int nx = e.n[0], ny = e.n[1], nz = e.n[2];
  double* b = s.p0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const double* src = interior + sy_f * std::size_t(j) + sz_f * std::size_t(k);
      double* dst = b + (std::size_t(k) * ny + j) * nx;
      for (int i = 0; i < nx; ++i) dst[i] = src[i] * scale;
    }
  const std::size_t sy = std::size_t(nx), sz = sy * std::size_t(ny);
  s.for_excluded([&](int i, int j, int k) { b[std::size_t(i) + sy * j + sz * k] = 0.0; });
  s.run(alpha, beta);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      double* dst = interior + sy_f * std::size_t(j) + sz_f * std::size_t(k);
      const double* src = b + (std::size_t(k) * ny + j) * nx;
      std::memcpy(dst, src, std::size_t(nx) * sizeof(double));
    }
  s.for_excluded(
      [&](int i, int j, int k) { interior[std::size_t(i) + sy_f * j + sz_f * k] = 0.0; });
}

}  // namespace fsi::fluid
