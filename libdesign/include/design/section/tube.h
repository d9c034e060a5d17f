#pragma once
// Hollow circular (tube) cross-section of a shaft.

#include <string>

namespace design::section {

/// A circular tube given by its outer diameter and wall thickness. A solid shaft is a tube with
/// wall_thickness_m == outer_diameter_m / 2.
struct TubeSection {
  double outer_diameter_m{};  ///< outer diameter Do [m], > 0
  double wall_thickness_m{};  ///< wall thickness t [m], 0 < t ≤ Do/2

  /// Positive, finite values and t ≤ Do/2 (t = Do/2 is the solid shaft). Names the bad field
  /// in `error` (if non-null).
  bool IsValid(std::string* error) const;
  /// True for a hollow section, t < Do/2.
  bool IsHollow() const;
};

/// Exact geometric properties of the annulus (no thin-wall approximation).
struct TubeProperties {
  double outer_radius_m{};    ///< Ro = Do/2 [m]
  double inner_radius_m{};    ///< Ri = Ro − t [m]
  double mean_radius_m{};     ///< R = Ro − t/2, the wall mid-surface radius [m]
  double area_m2{};           ///< A = π(Ro² − Ri²) [m²]
  double second_moment_m4{};  ///< I = π(Ro⁴ − Ri⁴)/4 about a diameter [m⁴]
  double polar_moment_m4{};   ///< J = π(Ro⁴ − Ri⁴)/2 [m⁴] (= 2I; the torsion constant)
  double radius_ratio{};      ///< m = Ri/Ro [-]
};

/// Geometric properties of `section` (throws design::InputError if invalid).
TubeProperties ComputeTubeProperties(const TubeSection& section);

/// Mass per unit length ρ A [kg/m] (throws design::InputError unless density > 0).
double MassPerLength(const TubeSection& section, double density_kg_m3);

/// Timoshenko shear coefficient of a hollow circular section, Cowper (1966), J. Appl. Mech. 33,
/// Table 1: k = 6(1+ν)(1+m²)² / [(7+6ν)(1+m²)² + (20+12ν)m²], m = Ri/Ro.
/// Limits: solid (m = 0) 6(1+ν)/(7+6ν); thin tube (m → 1) 2(1+ν)/(4+3ν) ≈ 0.53 for ν = 0.3.
/// Throws design::InputError unless −1 < ν ≤ 0.5.
double TimoshenkoShearCoefficient(const TubeSection& section, double poisson_ratio);

}  // namespace design::section
