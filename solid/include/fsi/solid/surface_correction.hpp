#pragma once
// Energy-based surface correction (Madenci & Oterkus 2014, §4.2): near a free surface a
// particle misses part of its family and is too soft. For each axis k, impose the uniaxial
// strain ε along k; the particle's strain energy density (ε² c/4) Σ_j ω n_k⁴ |ξ| V is compared
// with that of a full family, g_k = W_full / W_i. A bond ij with direction n gets the factor
// G = [Σ_k (n_k / ḡ_k)²]^(−1/2), ḡ_k = (g_k(i) + g_k(j))/2 (1 in the bulk).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "fsi/solid/lattice.hpp"

namespace fsi::solid {

// g_k for the given particles (global ids), 3 per particle.
std::vector<double> surface_correction_factors(const Lattice& lattice, const Stencil& stencil,
                                               std::span<const std::int64_t> gids);
double bond_correction(const std::vector<double>& g, std::size_t i, std::size_t j,
                       const std::array<int, 3>& offset);

}  // namespace fsi::solid
