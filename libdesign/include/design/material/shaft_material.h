#pragma once
// What a shaft segment is made of, as the beam finite elements see it (thesis App. A: one ρ, E, G
// and ξ per segment): an isotropic solid, or a laminated wall reduced by classical lamination
// theory to its equivalent moduli (Ch. 5.2, App. F, Table 5.2), either with the linear
// temperature law of Eq. 5.3. A driveline names its materials; the model builder evaluates them
// at the operating point's temperature, so that a ply angle or a temperature deviation reaches
// the rotor model through one path.

#include <string>

#include "design/material/equivalent_wall.h"
#include "design/material/layup.h"
#include "design/material/ply_strain.h"
#include "design/material/temperature.h"

namespace design::material {

/// A shaft material: isotropic constants, or a layup from which they follow.
struct ShaftMaterial {
  std::string name;  ///< for messages and reports
  /// Isotropic constants, used when `layup` is empty.
  double density_kg_m3{};        ///< ρ [kg/m³], ≥ 0
  double youngs_modulus_Pa{};    ///< E [Pa], > 0
  double shear_modulus_Pa{};     ///< G [Pa], > 0
  double stiffness_damping_s{};  ///< ξ of C = ξ K [s], ≥ 0
  /// The laminated wall, inner → outer. When it has plies, ρ, E*, G* and ξn come from it through
  /// ComputeEquivalentWall(layup, wall_options), the isotropic constants are ignored, and every
  /// tube made of it has the layup's thickness as its wall.
  Layup layup{};
  EquivalentWallOptions wall_options{};  ///< how E*, G* and ξn follow from the layup
  /// Strain allowables of the layup's plies (stated assumptions by default; ply_strain.h).
  PlyStrainAllowables ply_strain_allowables{};
  /// δk, δτ, δc of Eq. 5.3 [1/K]; zero: temperature independent.
  TemperatureSensitivity sensitivity{};
  /// Tn [K], the temperature the constants belong to; > 0 (informative: deviations are what
  /// the model takes). Default 85 °F, Table 5.2's Tn.
  double nominal_temperature_K{302.594444444444};

  /// True when the constants come from a layup.
  bool IsLaminate() const { return !layup.plies.empty(); }
  /// Checks the constants (or the layup and its options) and the sensitivities; names the bad
  /// field in `error` (if non-null), prefixed by the material's name.
  bool IsValid(std::string* error) const;
};

/// A ShaftMaterial at one temperature deviation: what a beam section takes.
struct ShaftMaterialState {
  double density_kg_m3{};            ///< ρ [kg/m³]
  double youngs_modulus_Pa{};        ///< E(T) = En (1 + δk δT) [Pa]
  double shear_modulus_Pa{};         ///< G(T) = Gn (1 + δτ δT) [Pa]
  double stiffness_damping_s{};      ///< ξ(T) = ξn (1 + δc δT) [s]
  double temperature_deviation_K{};  ///< δT [K]
  /// The wall thickness the material fixes: the layup's for a laminate [m]; 0 for an isotropic
  /// material (the tube's geometry decides).
  double wall_thickness_m{};
  /// ν = E/(2G) − 1, which only the Timoshenko shear coefficient uses. For a laminate it is not
  /// a physical Poisson ratio (Table 5.1's wall: −0.59, since ±45° plies give G* > E*).
  double BeamPoissonRatio() const { return youngs_modulus_Pa / (2 * shear_modulus_Pa) - 1; }
};

/// The nominal temperature-dependent constants of `material` (CLT for a laminate). Throws
/// design::InputError if the material is invalid.
TemperatureDependentMaterial NominalConstants(const ShaftMaterial& material);

/// `material` at the temperature deviation δT = T − Tn [K] (Eq. 5.3). At δT = 0 the isotropic
/// constants are returned exactly. Throws design::InputError if the material is invalid or δT
/// lies outside the range where the linear law keeps E, G and ξ positive.
ShaftMaterialState EvaluateShaftMaterial(const ShaftMaterial& material,
                                         double temperature_deviation_K = 0.0);

}  // namespace design::material
