#include "design/material/equivalent_wall.h"

#include <cmath>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::material {

bool EquivalentWallOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(damping_reference_frequency_Hz) && damping_reference_frequency_Hz > 0.0)) {
    if (error != nullptr) *error = "damping_reference_frequency_Hz must be positive";
    return false;
  }
  return true;
}

EquivalentWall ComputeEquivalentWall(const Layup& layup, const EquivalentWallOptions& options) {
  std::string why;
  DESIGN_THROW_UNLESS(options.IsValid(&why), "invalid EquivalentWallOptions: " + why);
  EquivalentWall w;
  w.laminate = AnalyzeLaminate(layup);  // validates the layup
  const EquivalentModuli& moduli = options.deformation == WallDeformation::kMembrane
                                       ? w.laminate.membrane
                                       : w.laminate.free_curvature;
  w.density_kg_m3 = w.laminate.density_kg_m3;
  w.youngs_modulus_Pa = moduli.axial_modulus_Pa;
  w.shear_modulus_Pa = moduli.shear_modulus_Pa;
  w.hoop_modulus_Pa = moduli.hoop_modulus_Pa;
  w.bending = LaminateLossFactor(layup, TubeBendingLoadCase(options.deformation));
  w.torsion = LaminateLossFactor(layup, TubeTorsionLoadCase(options.deformation));
  w.damping_reference_frequency_Hz = options.damping_reference_frequency_Hz;
  w.stiffness_damping_s = StiffnessProportionalDamping(
      w.bending.loss_factor, options.damping_reference_frequency_Hz * units::kHzToRadPerS);
  return w;
}

}  // namespace design::material
