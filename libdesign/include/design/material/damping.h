#pragma once
// Laminate damping: strain-energy weighting of the ply loss factors, and conversion of a loss
// factor to the stiffness-proportional viscous coefficient of the FE model.

#include <Eigen/Dense>

#include "design/material/layup.h"

namespace design::material {

/// How the mid-surface deformation of a load case is obtained from its resultants.
enum class WallDeformation {
  /// ε⁰ = A⁻¹ N, κ = 0 (membrane only, B neglected; consistent with thesis App. F).
  kMembrane,
  /// (ε⁰; κ) = [A B; B D]⁻¹ (N; M) (curvatures free).
  kFreeCurvature,
};

/// A load case on the tube wall: resultants per unit width.
struct WallLoadCase {
  Eigen::Vector3d force_resultants_N_m{Eigen::Vector3d::Zero()};  ///< (Nx, Ny, Nxy) [N/m]
  Eigen::Vector3d moment_resultants_N{Eigen::Vector3d::Zero()};   ///< (Mx, My, Mxy) [N·m/m]
  WallDeformation deformation{WallDeformation::kMembrane};
};

/// The wall load case of tube bending: a unit axial membrane resultant Nx, all others zero
/// (the bending stress of a thin tube is locally an axial membrane stress).
WallLoadCase TubeBendingLoadCase(WallDeformation deformation = WallDeformation::kMembrane);
/// The wall load case of tube torsion: a unit in-plane shear resultant Nxy, all others zero.
WallLoadCase TubeTorsionLoadCase(WallDeformation deformation = WallDeformation::kMembrane);

/// Result of a strain-energy-weighted loss-factor calculation.
struct LossFactorResult {
  double loss_factor{};  ///< η = Σ(ηl U1 + ηt U2 + ηlt U12) / Σ(U1 + U2 + U12) [-]
  double longitudinal_energy_fraction{};  ///< ΣU1 / U [-]
  double transverse_energy_fraction{};    ///< ΣU2 / U [-]
  double shear_energy_fraction{};         ///< ΣU12 / U [-]
};

/// Loss factor of `layup` under `load` by the strain-energy method of Adams & Bacon (1973) and
/// Ni & Adams (1984): in each ply, in its material axes, U1 = ½∫σ1ε1 dz, U2 = ½∫σ2ε2 dz,
/// U12 = ½∫τ12γ12 dz (integrated exactly over the ply thickness; with κ ≠ 0 the strains vary
/// linearly in z), and η = Σk(ηl U1 + ηt U2 + ηlt U12) / Σk(U1 + U2 + U12).
/// The result is independent of the load magnitude. Throws design::InputError if the layup is
/// invalid or the load is zero.
LossFactorResult LaminateLossFactor(const Layup& layup, const WallLoadCase& load);

/// Equivalent stiffness-proportional damping coefficient ξ [s] for a loss factor η at circular
/// frequency ω: the FE damping matrix is C = ξ K (thesis App. A, Eq. A.3, "ξs E A …"), whose
/// dissipation per cycle at ω matches that of a hysteretic loss factor η when ξ ω = η, so
/// ξ = η / ω. Throws design::InputError unless ω > 0 and η ≥ 0.
double StiffnessProportionalDamping(double loss_factor, double circular_frequency_rad_s);

}  // namespace design::material
