#pragma once
// Equivalent isotropic properties of a laminated tube wall for an isotropic beam FE model
// (thesis Ch. 5.2, Table 5.2, App. F).

#include <string>

#include "design/material/damping.h"
#include "design/material/lamination.h"

namespace design::material {

/// Options of ComputeEquivalentWall.
struct EquivalentWallOptions {
  /// Frequency at which the bending loss factor is converted to the viscous coefficient
  /// ξ = η/(2π f) [Hz], > 0. Table 5.2: "viscous damping based on loss-factor at 10 Hz".
  double damping_reference_frequency_Hz{10.0};
  /// Which deformation defines E*, G* and the loss factors. kMembrane reproduces the thesis
  /// (App. F: A matrix only); kFreeCurvature uses the full ABD compliance.
  WallDeformation deformation{WallDeformation::kMembrane};

  /// Names the bad field in `error` (if non-null).
  bool IsValid(std::string* error) const;
};

/// The equivalent isotropic wall: what the beam FE model consumes, plus the CLT detail.
struct EquivalentWall {
  double density_kg_m3{};      ///< ρ [kg/m³]
  double youngs_modulus_Pa{};  ///< E* = 1/(t (A⁻¹)11) axial modulus [Pa] (bending, axial)
  double shear_modulus_Pa{};   ///< G* = 1/(t (A⁻¹)66) in-plane shear modulus [Pa] (torsion)
  double hoop_modulus_Pa{};    ///< E*θ = 1/(t (A⁻¹)22) [Pa] (shell buckling, ovalisation)
  LossFactorResult bending{};  ///< loss factor of tube bending (Nx only)
  LossFactorResult torsion{};  ///< loss factor of tube torsion (Nxy only)
  /// ξn = η_bending / (2π f_ref) [s], the coefficient of C = ξ K (thesis Eq. A.3).
  /// The BENDING loss factor feeds it because (i) the thesis's FE model has one ξ for all of
  /// K and its damping and rotating-damping terms (Eqs. A.3, A.5) act on the bending modes
  /// that the AMB loop controls and whose whirl stability the rotating damping decides, and
  /// (ii) Table 5.2 attaches one damping value to the shaft with a bending-stiffness
  /// sensitivity δk. The torsion loss factor (reported, not used) differs: for Table 5.1 it is
  /// 0.0019 against 0.0034 in bending, so torsional modes get about 1.8× the damping that the
  /// strain-energy method predicts for them.
  double stiffness_damping_s{};
  double damping_reference_frequency_Hz{};  ///< f_ref used for ξn [Hz]
  LaminateAnalysis laminate{};              ///< A, B, D, both moduli variants, couplings
};

/// CLT + strain-energy damping for `layup` (throws design::InputError on invalid input).
EquivalentWall ComputeEquivalentWall(const Layup& layup, const EquivalentWallOptions& options = {});

}  // namespace design::material
