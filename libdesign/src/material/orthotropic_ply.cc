#include "design/material/orthotropic_ply.h"

#include <cmath>

#include "design/core/validation.h"

namespace design::material {
double OrthotropicPly::MinorPoissonRatio() const {
  return major_poisson_ratio * transverse_modulus_Pa / longitudinal_modulus_Pa;
}

bool OrthotropicPly::IsValid(std::string* error) const {
  if (!Positive(density_kg_m3)) return Fail(error, "density_kg_m3 must be positive");
  if (!Positive(longitudinal_modulus_Pa)) {
    return Fail(error, "longitudinal_modulus_Pa must be positive");
  }
  if (!Positive(transverse_modulus_Pa)) {
    return Fail(error, "transverse_modulus_Pa must be positive");
  }
  if (!Positive(in_plane_shear_modulus_Pa)) {
    return Fail(error, "in_plane_shear_modulus_Pa must be positive");
  }
  if (!std::isfinite(major_poisson_ratio)) {
    return Fail(error, "major_poisson_ratio must be finite");
  }
  // Plane-stress compliance positive definite ⇔ 1 − ν12 ν21 > 0 ⇔ |ν12| < sqrt(E1/E2).
  const double bound = std::sqrt(longitudinal_modulus_Pa / transverse_modulus_Pa);
  if (!(std::abs(major_poisson_ratio) < bound)) {
    return Fail(error, "major_poisson_ratio: |nu12| = " + std::to_string(major_poisson_ratio) +
                           " violates |nu12| < sqrt(E1/E2) = " + std::to_string(bound));
  }
  if (!NonNegative(longitudinal_loss_factor)) {
    return Fail(error, "longitudinal_loss_factor must be non-negative");
  }
  if (!NonNegative(transverse_loss_factor)) {
    return Fail(error, "transverse_loss_factor must be non-negative");
  }
  if (!NonNegative(shear_loss_factor)) return Fail(error, "shear_loss_factor must be non-negative");
  return true;
}

}  // namespace design::material
