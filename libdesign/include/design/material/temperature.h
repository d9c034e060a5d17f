#pragma once
// Linear temperature dependence of the equivalent shaft material (thesis Eqs. 5.1–5.3):
//   E(T) = En (1 + δk δT),  G(T) = Gn (1 + δτ δT),  ξ(T) = ξn (1 + δc δT),  δT = T − Tn.
// Sensitivities are stored per kelvin of deviation; Table 5.2 gives them in %/°F, which the
// study-file edge converts with SensitivityFromPercentPerDegF (a deviation of 1 °F is 5/9 K, so
// a per-°F sensitivity is multiplied by 9/5 to become per-K).

#include <string>

#include "design/material/equivalent_wall.h"
#include "design/material/isotropic.h"

namespace design::material {

/// Relative sensitivities of the equivalent material to a temperature deviation [1/K].
struct TemperatureSensitivity {
  double bending_stiffness_per_K{0.0};  ///< δk: relative change of E per kelvin [1/K]
  double torsion_stiffness_per_K{0.0};  ///< δτ: relative change of G per kelvin [1/K]
  double damping_per_K{0.0};            ///< δc: relative change of ξ per kelvin [1/K]
};

/// Converts sensitivities given in percent per °F (Table 5.2's units) to per kelvin.
TemperatureSensitivity SensitivityFromPercentPerDegF(double bending_stiffness_percent_per_degF,
                                                     double torsion_stiffness_percent_per_degF,
                                                     double damping_percent_per_degF);

/// A material whose E, G and ξ vary linearly with the temperature deviation (Eq. 5.3).
struct TemperatureDependentMaterial {
  double density_kg_m3{};                ///< ρ [kg/m³], > 0 (temperature independent)
  double nominal_youngs_modulus_Pa{};    ///< En = E(Tn) [Pa], > 0
  double nominal_shear_modulus_Pa{};     ///< Gn = G(Tn) [Pa], > 0
  double nominal_stiffness_damping_s{};  ///< ξn = ξ(Tn) [s], ≥ 0 (C = ξ K)
  double nominal_temperature_K{};        ///< Tn [K], > 0 (thesis: 85 °F = 302.59 K); informative
  TemperatureSensitivity sensitivity{};  ///< δk, δτ, δc [1/K]

  /// Names the bad field in `error` (if non-null).
  bool IsValid(std::string* error) const;
};

/// The material at one temperature deviation: the values the FE model consumes.
struct MaterialState {
  double density_kg_m3{};            ///< ρ [kg/m³]
  double youngs_modulus_Pa{};        ///< E(T) [Pa]
  double shear_modulus_Pa{};         ///< G(T) [Pa]
  double stiffness_damping_s{};      ///< ξ(T) [s]
  double temperature_deviation_K{};  ///< δT = T − Tn [K]
};

/// The open interval of deviations on which the linear law keeps E, G and ξ positive:
/// each factor 1 + δ δT vanishes at δT = −1/δ (for δ ≠ 0). ξ is included so that a damping
/// that would change sign is rejected as well (a ξn of zero imposes no bound).
struct TemperatureDeviationRange {
  double lowest_K{};   ///< infimum of valid δT [K] (−∞ if unbounded)
  double highest_K{};  ///< supremum of valid δT [K] (+∞ if unbounded)
  /// lowest_K < δT < highest_K.
  bool Contains(double temperature_deviation_K) const;
};

/// Valid range of δT for `material`.
TemperatureDeviationRange ValidTemperatureDeviationRange(
    const TemperatureDependentMaterial& material);

/// E, G, ξ at deviation δT (Eq. 5.3). Throws design::InputError if the material is invalid or
/// δT is outside ValidTemperatureDeviationRange.
MaterialState EvaluateMaterialState(const TemperatureDependentMaterial& material,
                                    double temperature_deviation_K);

/// A temperature-dependent material from a laminate's equivalent wall (ρ, E*, G*, ξn).
TemperatureDependentMaterial MakeTemperatureDependent(const EquivalentWall& wall,
                                                      const TemperatureSensitivity& sensitivity,
                                                      double nominal_temperature_K);

/// A temperature-dependent material from an isotropic one; ξn = η/(2π f_ref).
TemperatureDependentMaterial MakeTemperatureDependent(const IsotropicMaterial& material,
                                                      double damping_reference_frequency_Hz,
                                                      const TemperatureSensitivity& sensitivity,
                                                      double nominal_temperature_K);

}  // namespace design::material
