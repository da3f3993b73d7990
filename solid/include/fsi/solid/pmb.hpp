#pragma once
// Prototype microelastic brittle (PMB) material: the bond-level physics only, no loops
// (DESIGN.md §4). Pair force density f = c s λ ζ/|ζ| (N/m^6 per unit volume of each partner),
// pair energy density w = c s² |ξ| / 2, λ = 0 forever once s > s0 (tension only).
#include <cmath>

namespace fsi::solid {

struct PmbMaterial {
  double c = 0.0;        // micromodulus c0 (N/m^6 in 3D)
  double s0 = 0.0;       // critical stretch
  double density = 0.0;  // kg/m^3
  double horizon = 0.0;  // δ (m)

  // 3D: c0 = 12E/(πδ⁴), s0 = √(5G0/(6Eδ)).
  // 2D (thickness t): plane stress c0 = 9E/(πtδ³), s0 = √(4πG0/(9Eδ));
  //                   plane strain c0 = 48E/(5πtδ³), s0 = √(5πG0/(12Eδ)).
  // s0_direct > 0 replaces the s0 from G0.
  static PmbMaterial make(int dimension, bool plane_strain, double thickness, double youngs_modulus,
                          double fracture_energy, double s0_direct, double horizon, double density) {
    PmbMaterial m;
    const double pi = 3.14159265358979323846;
    const double E = youngs_modulus, d = horizon, G0 = fracture_energy;
    m.density = density;
    m.horizon = horizon;
    if (dimension == 3) {
      m.c = 12.0 * E / (pi * d * d * d * d);
      m.s0 = std::sqrt(5.0 * G0 / (6.0 * E * d));
    } else if (!plane_strain) {
      m.c = 9.0 * E / (pi * thickness * d * d * d);
      m.s0 = std::sqrt(4.0 * pi * G0 / (9.0 * E * d));
    } else {
      m.c = 48.0 * E / (5.0 * pi * thickness * d * d * d);
      m.s0 = std::sqrt(5.0 * pi * G0 / (12.0 * E * d));
    }
    if (s0_direct > 0.0) m.s0 = s0_direct;
    return m;
  }

  double stretch(double r, double length) const { return (r - length) / length; }
  // Force density magnitude per unit partner volume, weight ω (partial volume, correction).
  double force(double s, double weight) const { return c * weight * s; }
  // Energy density of one bond per unit volume² (J/m^6): w = ω c s² |ξ| / 2.
  double energy(double s, double length, double weight) const { return 0.5 * weight * c * s * s * length; }
  bool breaks(double s) const { return s > s0; }
};

}  // namespace fsi::solid
