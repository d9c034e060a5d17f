#include "design/material/ply_strain.h"

#include <cmath>

#include "design/core/error.h"
#include "design/core/validation.h"
#include "design/material/lamination.h"

namespace design::material {

bool PlyStrainAllowables::IsValid(std::string* error) const {
  if (!Positive(fibre_tension)) return Fail(error, "fibre_tension must be positive");
  if (!Positive(fibre_compression)) return Fail(error, "fibre_compression must be positive");
  if (!Positive(transverse_tension)) return Fail(error, "transverse_tension must be positive");
  if (!Positive(transverse_compression)) {
    return Fail(error, "transverse_compression must be positive");
  }
  if (!Positive(in_plane_shear)) return Fail(error, "in_plane_shear must be positive");
  return true;
}

PlyStrainResult WorstPlyStrain(const Layup& layup, double outer_radius_m, double curvature_per_m,
                               const PlyStrainAllowables& allowables) {
  std::string why;
  DESIGN_THROW_UNLESS(layup.IsValid(&why), "WorstPlyStrain: layup: " + why);
  DESIGN_THROW_UNLESS(allowables.IsValid(&why), "WorstPlyStrain: allowables: " + why);
  DESIGN_THROW_UNLESS(Positive(outer_radius_m) && layup.Thickness() <= outer_radius_m,
                      "WorstPlyStrain: the outer radius must be positive and at least the wall "
                      "thickness");
  DESIGN_THROW_UNLESS(NonNegative(curvature_per_m),
                      "WorstPlyStrain: the curvature must be finite and >= 0");
  // The wall strains per unit axial strain under an axial resultant alone.
  const Eigen::Matrix3d a = ComputeLaminateStiffness(layup).A.inverse();
  const Eigen::Vector3d per_axial(1.0, a(0, 1) / a(0, 0), a(0, 2) / a(0, 0));
  PlyStrainResult out;
  double r = outer_radius_m - layup.Thickness();
  for (std::size_t k = 0; k < layup.plies.size(); ++k) {
    const Ply& ply = layup.plies[k];
    r += ply.thickness_m;  // the ply's outer radius
    const Eigen::Vector3d e = StrainToPlyAxes(ply.angle_rad) * (curvature_per_m * r * per_axial);
    // Tension side e, compression side −e: each component meets both of its allowables.
    struct Candidate {
      double ratio;
      const char* name;
    };
    const Candidate candidates[] = {
        {e(0) >= 0 ? e(0) / allowables.fibre_tension : -e(0) / allowables.fibre_compression,
         e(0) >= 0 ? "fibre tension" : "fibre compression"},
        {e(0) >= 0 ? e(0) / allowables.fibre_compression : -e(0) / allowables.fibre_tension,
         e(0) >= 0 ? "fibre compression" : "fibre tension"},
        {e(1) >= 0 ? e(1) / allowables.transverse_tension
                   : -e(1) / allowables.transverse_compression,
         e(1) >= 0 ? "transverse tension" : "transverse compression"},
        {e(1) >= 0 ? e(1) / allowables.transverse_compression
                   : -e(1) / allowables.transverse_tension,
         e(1) >= 0 ? "transverse compression" : "transverse tension"},
        {std::abs(e(2)) / allowables.in_plane_shear, "in-plane shear"},
    };
    for (const Candidate& c : candidates) {
      if (out.ply < 0 || c.ratio > out.ratio) {
        out.ratio = c.ratio;
        out.ply = static_cast<int>(k);
        out.epsilon1 = e(0);
        out.epsilon2 = e(1);
        out.gamma12 = e(2);
        out.governing = c.name;
      }
    }
  }
  return out;
}

}  // namespace design::material
