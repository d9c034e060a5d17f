#pragma once
// Classical lamination theory (CLT): ply stiffness, its rotation, the laminate A, B, D
// matrices, equivalent tube-wall moduli and the couplings a layup carries.
// References: R. M. Jones, Mechanics of Composite Materials (1975), Ch. 2 and 4; thesis App. F
// (Eqs. F.1–F.5). Strains are engineering strains (γ12 = 2ε12), vectors ordered (x, y, xy).

#include <Eigen/Dense>

#include "design/material/layup.h"

namespace design::material {

/// Plane-stress reduced stiffness Q of a ply in its principal axes, σ = Q ε with
/// σ = (σ1, σ2, τ12), ε = (ε1, ε2, γ12) (Jones 1975 Eq. 2.61):
/// Q11 = E1/(1−ν12ν21), Q22 = E2/(1−ν12ν21), Q12 = ν12 E2/(1−ν12ν21), Q66 = G12.
Eigen::Matrix3d ReducedStiffness(const OrthotropicPly& ply);

/// Matrix taking wall-axis engineering strains (εx, εy, γxy) to ply-axis engineering strains
/// (ε1, ε2, γ12) for a ply at `angle_rad` (see layup.h for the sign convention):
/// ε1 = c²εx + s²εy + cs γxy, ε2 = s²εx + c²εy − cs γxy, γ12 = −2cs εx + 2cs εy + (c²−s²) γxy.
/// (This is R T R⁻¹ of Jones 1975 Eq. 2.84–2.85 with R the Reuter matrix.)
Eigen::Matrix3d StrainToPlyAxes(double angle_rad);

/// Transformed reduced stiffness Q̄(θ) = Tεᵀ Q Tε, with Tε = StrainToPlyAxes(θ), so that
/// (σx, σy, τxy) = Q̄ (εx, εy, γxy) (Jones 1975 Eq. 2.84; thesis Eq. F.3 writes T⁻¹ Q T⁻ᵀ in
/// its own notation).
Eigen::Matrix3d TransformedReducedStiffness(const OrthotropicPly& ply, double angle_rad);

/// Laminate stiffness (Jones 1975 Eq. 4.22–4.24), relating the resultants per unit width to the
/// mid-surface strains ε⁰ and curvatures κ:
///   (N; M) = [A B; B D] (ε⁰; κ),  A = Σ Q̄k (zk − zk−1),  B = ½ Σ Q̄k (zk² − zk−1²),
///   D = ⅓ Σ Q̄k (zk³ − zk−1³),  z from the mid-surface, outward positive (layup.h).
struct LaminateStiffness {
  Eigen::Matrix3d A{Eigen::Matrix3d::Zero()};  ///< extensional stiffness [N/m]
  Eigen::Matrix3d B{Eigen::Matrix3d::Zero()};  ///< extension–bending coupling [N]
  Eigen::Matrix3d D{Eigen::Matrix3d::Zero()};  ///< bending stiffness [N·m]
  double thickness_m{};                        ///< total wall thickness t [m]

  /// The 6×6 matrix [A B; B D].
  Eigen::Matrix<double, 6, 6> Abd() const;
  /// The 6×6 compliance [A B; B D]⁻¹ (mid-surface strains and curvatures per unit resultant).
  Eigen::Matrix<double, 6, 6> AbdCompliance() const;
  /// Bending stiffness with free membrane strains, D* = D − B A⁻¹ B (equals D when B = 0).
  Eigen::Matrix3d ReducedBendingStiffness() const;
};

/// Computes A, B, D for `layup` (throws design::InputError if the layup is invalid).
LaminateStiffness ComputeLaminateStiffness(const Layup& layup);

/// Equivalent in-plane engineering constants of the wall from a 3×3 membrane compliance a
/// (Jones 1975 Eq. 4.46 style; thesis Eq. F.5): Ex = 1/(t a11), Ey = 1/(t a22),
/// Gxy = 1/(t a66), νxy = −a12/a11.
struct EquivalentModuli {
  double axial_modulus_Pa{};    ///< E* along the shaft axis x [Pa]
  double hoop_modulus_Pa{};     ///< E*θ in the hoop direction y [Pa]
  double shear_modulus_Pa{};    ///< G* in-plane (torsional) shear [Pa]
  double axial_hoop_poisson{};  ///< νxy [-] (hoop contraction per axial strain)
};

/// Symmetry, balance and the magnitude of each coupling of a layup, and what neglecting the
/// couplings costs in the equivalent moduli (the thesis's App. F neglects B and D16/D26).
/// Coupling magnitudes are dimensionless ratios:
///   extension_bending = max|Bij| / sqrt(max Aii · max Dii)  (0 for a mid-plane symmetric layup),
///   extension_shear   = max(|A16|/sqrt(A11 A66), |A26|/sqrt(A22 A66))   (0 when balanced),
///   bending_twist     = max(|D16|/sqrt(D11 D66), |D26|/sqrt(D22 D66)).
struct CouplingReport {
  bool symmetric{};            ///< mid-plane symmetric: B = 0 (to a relative 1e-12)
  bool balanced{};             ///< A16 = A26 = 0 (to a relative 1e-12)
  double extension_bending{};  ///< see above [-]
  double extension_shear{};    ///< see above [-]
  double bending_twist{};      ///< see above [-]
};

/// Everything CLT says about a tube wall.
struct LaminateAnalysis {
  LaminateStiffness stiffness{};
  /// Moduli from the membrane compliance A⁻¹ alone (thesis App. F, Eq. F.5): couplings with
  /// bending neglected, i.e. curvatures held at zero.
  EquivalentModuli membrane{};
  /// Moduli from the upper-left 3×3 block of the full compliance [A B; B D]⁻¹: curvatures free
  /// (moment resultants zero). Equals `membrane` when B = 0.
  EquivalentModuli free_curvature{};
  /// (free_curvature − membrane)/membrane for axial, hoop and shear modulus [-]: the cost of
  /// neglecting the extension–bending coupling. The truth for a closed tube lies between the
  /// two (the tube's curvature restrains the wall's bending).
  double axial_modulus_relative_difference{};
  double hoop_modulus_relative_difference{};
  double shear_modulus_relative_difference{};
  CouplingReport couplings{};
  double density_kg_m3{};  ///< thickness-weighted density [kg/m³]
};

/// Runs CLT on `layup` (throws design::InputError if invalid).
LaminateAnalysis AnalyzeLaminate(const Layup& layup);

}  // namespace design::material
