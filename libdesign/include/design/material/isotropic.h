#pragma once
// Isotropic linear-elastic material with an optional structural loss factor.

#include <optional>
#include <string>

namespace design::material {

/// An isotropic, linear-elastic material. E and G are both stored because the shaft finite
/// elements use them independently (E·A, E·I in bending and axial, G·J in torsion; thesis
/// App. A, Eq. A.4). The Poisson ratio is then *derived*, ν = E/(2G) − 1; if a value is also
/// given it must agree with the derived one to within kPoissonConsistencyTolerance (relative
/// error of G). Example: the AH-64 aluminium of Table 4.1 (E = 75 GPa, G = 27 GPa) implies
/// ν = 0.389.
struct IsotropicMaterial {
  double density_kg_m3{};      ///< mass density ρ [kg/m³], > 0
  double youngs_modulus_Pa{};  ///< Young's modulus E [Pa], > 0
  double shear_modulus_Pa{};   ///< shear modulus G [Pa], > 0, with −1 < E/(2G) − 1 < 0.5
  /// Optional stated Poisson ratio [-]; when set it is checked against E/(2G) − 1.
  std::optional<double> poisson_ratio{};
  /// Structural (hysteretic) loss factor η [-], ≥ 0; 0 means undamped.
  double loss_factor{0.0};

  /// Relative tolerance on |G − E/(2(1+ν))| / G when ν is given: 1 %, loose enough for
  /// handbook values quoted to three significant figures.
  static constexpr double kPoissonConsistencyTolerance = 1e-2;

  /// ν = E/(2G) − 1 (isotropic elasticity).
  double DerivedPoissonRatio() const;
  /// Checks positivity, the thermodynamic range −1 < ν < 0.5 and, when ν is given, its
  /// consistency with E and G. Writes a message naming the bad field to `error` (if non-null).
  bool IsValid(std::string* error) const;
};

/// Builds an isotropic material from E and ν (G = E/(2(1+ν))); ν is kept as the stated value.
IsotropicMaterial MakeIsotropicFromPoisson(double density_kg_m3, double youngs_modulus_Pa,
                                           double poisson_ratio, double loss_factor = 0.0);

}  // namespace design::material
