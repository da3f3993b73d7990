#include "fsi/solid/porous_medium.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "fsi/error.hpp"

namespace fsi::solid {

namespace {
// SplitMix64 (Steele, Lea & Flood 2014): a small, well-mixed generator with a fixed output.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};
}  // namespace

PorousMedium::PorousMedium(const PorousSpec& spec) : spec_(spec), radius_(0.5 * spec.diameter) {
  const double h = spec.spacing;
  if (!(spec.diameter > 0.0) || !(h > 0.0))
    throw UserError("porous medium: diameter and the lattice spacing must be > 0");
  if (!(spec.porosity > 0.0 && spec.porosity < 1.0))
    throw UserError("porous medium: target porosity must be in (0, 1)");
  std::array<int, 3> n{};
  for (int d = 0; d < 3; ++d) {
    n[d] = int(std::floor((spec.max[d] - spec.min[d]) / h + 1e-9));
    if (n[d] < 1) throw UserError("porous medium: the box is thinner than one lattice spacing");
    grid_lo_[d] = spec.min[d] - radius_;
    cells_[d] = std::max(1, int(std::ceil((spec.max[d] - spec.min[d] + spec.diameter) / spec.diameter)));
  }
  bucket_.assign(std::size_t(cells_[0]) * std::size_t(cells_[1]) * std::size_t(cells_[2]), {});
  const std::size_t total = std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
  std::vector<std::uint8_t> covered(total, 0);  // lattice point inside some sphere
  std::size_t covered_count = 0;
  const bool solid_mode = spec.mode == PorousSpec::Mode::SolidSpheres;
  const auto porosity_of = [&](std::size_t c) {
    return solid_mode ? 1.0 - double(c) / double(total) : double(c) / double(total);
  };
  SplitMix64 rng{spec.seed};
  const double r2 = radius_ * radius_;
  const double sphere_share = (4.0 / 3.0) * 3.14159265358979 * r2 * radius_ / (double(total) * h * h * h);
  // Solid spheres lower the porosity from 1; void spheres raise it from 0. Stop at the sphere
  // whose porosity is nearest the target.
  double previous = porosity_of(0);
  const std::size_t cap = std::size_t(200.0 / std::max(sphere_share, 1e-12)) + 1000;
  while ((solid_mode ? previous > spec.porosity : previous < spec.porosity) && centres_.size() < cap) {
    std::array<double, 3> c{};
    for (int d = 0; d < 3; ++d)
      c[d] = spec.min[d] - radius_ + rng.uniform() * (spec.max[d] - spec.min[d] + spec.diameter);
    std::size_t added = 0;
    std::array<int, 3> lo{}, hi{};
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::max(0, int(std::floor((c[d] - radius_ - spec.min[d]) / h - 0.5)));
      hi[d] = std::min(n[d] - 1, int(std::ceil((c[d] + radius_ - spec.min[d]) / h - 0.5)));
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const double dx = spec.min[0] + (i + 0.5) * h - c[0], dy = spec.min[1] + (j + 0.5) * h - c[1],
                       dz = spec.min[2] + (k + 0.5) * h - c[2];
          if (dx * dx + dy * dy + dz * dz > r2) continue;
          std::uint8_t& cell = covered[(std::size_t(k) * std::size_t(n[1]) + std::size_t(j)) * std::size_t(n[0]) +
                                       std::size_t(i)];
          if (!cell) {
            cell = 1;
            ++added;
          }
        }
    const double next = porosity_of(covered_count + added);
    const bool crossed = solid_mode ? next <= spec.porosity : next >= spec.porosity;
    if (crossed && std::abs(previous - spec.porosity) < std::abs(next - spec.porosity)) break;
    centres_.push_back(c);
    index_sphere(centres_.size() - 1);
    covered_count += added;
    previous = next;
  }
  porosity_ = previous;
  if (std::abs(porosity_ - spec.porosity) > 0.01) {
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "porous medium: reached porosity %.4f for the target %.4f (one sphere is %.2g of the "
                  "box): use a smaller diameter, a larger box or a finer spacing",
                  porosity_, spec.porosity, sphere_share);
    throw UserError(msg);
  }
}

void PorousMedium::index_sphere(std::size_t s) {
  std::array<int, 3> c{};
  for (int d = 0; d < 3; ++d)
    c[d] = std::clamp(int((centres_[s][d] - grid_lo_[d]) / spec_.diameter), 0, cells_[d] - 1);
  bucket_[(std::size_t(c[2]) * std::size_t(cells_[1]) + std::size_t(c[1])) * std::size_t(cells_[0]) +
          std::size_t(c[0])]
      .push_back(std::uint32_t(s));
}

bool PorousMedium::in_any_sphere(const std::array<double, 3>& x) const {
  std::array<int, 3> c{};
  for (int d = 0; d < 3; ++d) c[d] = int(std::floor((x[d] - grid_lo_[d]) / spec_.diameter));
  const double r2 = radius_ * radius_;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int i = c[0] + di, j = c[1] + dj, k = c[2] + dk;
        if (i < 0 || j < 0 || k < 0 || i >= cells_[0] || j >= cells_[1] || k >= cells_[2]) continue;
        for (const std::uint32_t s :
             bucket_[(std::size_t(k) * std::size_t(cells_[1]) + std::size_t(j)) * std::size_t(cells_[0]) + std::size_t(i)]) {
          const double dx = x[0] - centres_[s][0], dy = x[1] - centres_[s][1], dz = x[2] - centres_[s][2];
          if (dx * dx + dy * dy + dz * dz <= r2) return true;
        }
      }
  return false;
}

bool PorousMedium::contains(const std::array<double, 3>& x) const {
  for (int d = 0; d < 3; ++d)
    if (x[d] < spec_.min[d] || x[d] > spec_.max[d]) return false;
  const bool in_sphere = in_any_sphere(x);
  return spec_.mode == PorousSpec::Mode::SolidSpheres ? in_sphere : !in_sphere;
}

}  // namespace fsi::solid
