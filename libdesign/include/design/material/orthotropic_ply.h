#pragma once
// A unidirectional (orthotropic, transversely isotropic in plane stress) composite ply.

#include <string>

namespace design::material {

/// Material constants of one unidirectional ply in its principal axes: 1 = fibre direction,
/// 2 = in-plane transverse direction (plane stress, Jones 1975 §2.5). The thesis's Table 5.1
/// lists these for the FMC ply (El, Et, Glt, ν, ηl, ηt, ηtl).
struct OrthotropicPly {
  double density_kg_m3{};              ///< ρ [kg/m³], > 0
  double longitudinal_modulus_Pa{};    ///< E1 = El, along the fibres [Pa], > 0
  double transverse_modulus_Pa{};      ///< E2 = Et, across the fibres [Pa], > 0
  double in_plane_shear_modulus_Pa{};  ///< G12 = Glt [Pa], > 0
  /// Major Poisson ratio ν12 [-]: transverse contraction for a stress along the fibres
  /// (ε2 = −ν12 ε1 under σ1 alone). The minor ratio is ν21 = ν12 E2/E1.
  double major_poisson_ratio{};
  double longitudinal_loss_factor{0.0};  ///< ηl [-], ≥ 0, for the σ1·ε1 strain energy
  double transverse_loss_factor{0.0};    ///< ηt [-], ≥ 0, for the σ2·ε2 strain energy
  double shear_loss_factor{0.0};         ///< ηlt [-], ≥ 0, for the τ12·γ12 strain energy

  /// ν21 = ν12·E2/E1 (reciprocity of the compliance matrix, Jones 1975 Eq. 2.67).
  double MinorPoissonRatio() const;
  /// Positive density and moduli, non-negative loss factors, and the thermodynamic bound
  /// |ν12| < sqrt(E1/E2) (positive-definite compliance, Jones 1975 §2.4, Eq. 2.79).
  /// Names the bad field in `error` (if non-null).
  bool IsValid(std::string* error) const;
};

}  // namespace design::material
