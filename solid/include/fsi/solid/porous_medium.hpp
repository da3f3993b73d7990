#pragma once
// A random porous medium in a box (DESIGN.md §5): spheres of diameter D placed uniformly at
// random (centres in the box grown by D/2, so the medium is statistically the same up to the
// box faces) until the porosity measured on the solid's lattice reaches the target. Two modes:
//   solid spheres: the medium is the union of the spheres, clipped to the box;
//   void spheres:  the spheres are carved out of a solid box.
// The porosity is counted on the lattice points box.min + (i + ½)Δ_s inside the box with the
// same point-in-sphere test that contains() uses, so it is the porosity the particles have when
// the solid's lattice is aligned with the box (its lower corner on a lattice cell corner).
// Reproducible from the seed on every platform (its own 64-bit generator, no std distributions).
#include <array>
#include <cstdint>
#include <vector>

namespace fsi::solid {

struct PorousSpec {
  enum class Mode { SolidSpheres, VoidSpheres };
  std::array<double, 3> min{}, max{};  // box corners (m)
  double diameter = 0.0;               // sphere diameter D (m)
  double porosity = 0.5;               // target void fraction in the box
  std::uint64_t seed = 1;
  Mode mode = Mode::SolidSpheres;
  double spacing = 0.0;  // lattice spacing Δ_s the porosity is measured on (m)
};

class PorousMedium {
 public:
  // Throws UserError when the target cannot be met within 0.01 (one sphere is too large a part of
  // the box, or the box holds no lattice point).
  explicit PorousMedium(const PorousSpec& spec);

  bool contains(const std::array<double, 3>& x) const;
  double achieved_porosity() const { return porosity_; }
  std::size_t sphere_count() const { return centres_.size(); }
  const PorousSpec& spec() const { return spec_; }
  const std::vector<std::array<double, 3>>& centres() const { return centres_; }

 private:
  bool in_any_sphere(const std::array<double, 3>& x) const;
  void index_sphere(std::size_t s);

  PorousSpec spec_;
  double radius_ = 0.0;
  double porosity_ = 1.0;
  std::vector<std::array<double, 3>> centres_;
  // Bucket grid of cell size D over the grown box: spheres whose centre lies in each cell.
  std::array<int, 3> cells_{};
  std::array<double, 3> grid_lo_{};
  std::vector<std::vector<std::uint32_t>> bucket_;
};

}  // namespace fsi::solid
