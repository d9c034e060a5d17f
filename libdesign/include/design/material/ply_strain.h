#pragma once
// Ply strains of a laminated tube wall in bending, and the worst ply strain against strain
// allowables (for the static bending a rigidly coupled shaft takes through its AMBs, thesis
// Fig. 8.1; robust/static_alignment.h gives the curvature).
//
// A tube bent to curvature κ carries the axial strain εx = κ r cos φ at radius r and angle φ
// from the bending plane. The wall is taken as a flat laminate (layup.h) with the bending
// stress its only resultant: N_y = N_xy = 0, so the wall strains are (εx, εy, γxy) =
// εx (1, a12/a11, a16/a11) with a = A⁻¹ the membrane compliance (Jones 1975 Eq. 4.22; the
// wall's own curvatures are neglected, as in the equivalent moduli of App. F). Each ply is
// judged at its outer radius r_k (where |εx| is largest in it), on both the tension (φ = 0) and
// compression (φ = π) side; its principal strains (ε1, ε2, γ12) follow from StrainToPlyAxes at
// the ply angle. The strain ratio of a ply is the largest of |ε1| over the fibre allowable of
// its sign, |ε2| over the transverse allowable of its sign and |γ12| over the shear allowable
// (a maximum-strain criterion, Jones 1975 Sec. 2.9.3).

#include <string>

#include "design/material/layup.h"

namespace design::material {

/// Strain allowables of a ply in its principal axes (maximum-strain criterion), engineering
/// strains, all > 0. The defaults are stated assumptions of the order of carbon/epoxy design
/// values (not the thesis's, which gives none): fibre 1.0 % tension, 0.8 % compression;
/// transverse 0.5 % tension, 1.2 % compression; in-plane shear 1.5 %.
struct PlyStrainAllowables {
  double fibre_tension{0.010};           ///< ε1 in tension [-]
  double fibre_compression{0.008};       ///< |ε1| in compression [-]
  double transverse_tension{0.005};      ///< ε2 in tension [-]
  double transverse_compression{0.012};  ///< |ε2| in compression [-]
  double in_plane_shear{0.015};          ///< |γ12| [-]
  /// Finite and > 0; names the bad field.
  bool IsValid(std::string* error) const;
};

/// The worst ply of a bent tube wall.
struct PlyStrainResult {
  double ratio{0.0};  ///< the largest ply strain ratio (≤ 1: within the allowables) [-]
  int ply{-1};        ///< its ply (inner surface first)
  /// Its principal strains on the tension side (φ = 0; the compression side is their negative).
  double epsilon1{0.0}, epsilon2{0.0}, gamma12{0.0};
  /// Which allowable governs: "fibre tension", "fibre compression", "transverse tension",
  /// "transverse compression" or "in-plane shear".
  std::string governing;
};

/// The worst ply strain ratio of a tube wall `layup` with outer radius `outer_radius_m` bent to
/// curvature `curvature_per_m` (≥ 0), against `allowables`. Throws InputError for an invalid
/// layup or allowables, a wall thicker than the radius or a negative curvature.
PlyStrainResult WorstPlyStrain(const Layup& layup, double outer_radius_m, double curvature_per_m,
                               const PlyStrainAllowables& allowables = {});

}  // namespace design::material
