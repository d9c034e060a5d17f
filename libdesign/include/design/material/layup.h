#pragma once
// A laminated tube wall: an ordered stack of plies.
//
// Conventions (used throughout design::material and design::section):
//  - Wall axes: x along the shaft axis, y the hoop (circumferential) direction, z the outward
//    radial normal; (x, y, z) is right-handed, so y = z × x.
//  - A ply angle θ [rad] is the angle from the shaft axis x to the fibre direction 1, positive
//    from x towards y (right-handed about the outward normal z). θ = 0: axial fibres,
//    θ = ±π/2: hoop fibres (−π/2 and +π/2 are the same ply).
//  - Plies are listed from the INNER surface (first) to the OUTER surface (last). z is
//    measured from the wall mid-surface, outward positive: ply k occupies
//    [z_{k−1}, z_k] with z_0 = −t/2 and z_n = +t/2 (Jones 1975 Fig. 4-7; thesis Fig. F.2).
//  - The wall is treated as a flat plate (classical lamination theory); the curvature of the
//    tube is neglected, which is accurate for t/R ≪ 1 (FMC tube: t/R = 0.055).

#include <string>
#include <vector>

#include "design/material/orthotropic_ply.h"

namespace design::material {

/// One ply of a laminate.
struct Ply {
  OrthotropicPly material{};  ///< ply constants in the ply's principal axes
  double angle_rad{};         ///< fibre angle θ from the shaft axis towards the hoop [rad]
  double thickness_m{};       ///< ply thickness [m], > 0
};

/// An ordered stack of plies, inner surface first (see the conventions above).
struct Layup {
  std::vector<Ply> plies{};  ///< inner → outer

  /// Total wall thickness Σ t_k [m].
  double Thickness() const;
  /// Thickness-weighted mean density Σ ρ_k t_k / t [kg/m³].
  double Density() const;
  /// Non-empty, every ply valid, every thickness positive and every angle finite. Names the
  /// offending ply index and field in `error` (if non-null).
  bool IsValid(std::string* error) const;
};

/// A layup of identical plies of one material: `angles_rad` inner → outer, each of
/// thickness `ply_thickness_m`.
Layup MakeLayup(const OrthotropicPly& material, const std::vector<double>& angles_rad,
                double ply_thickness_m);

}  // namespace design::material
