#include "design/material/isotropic.h"

#include <cmath>

#include "design/core/validation.h"

namespace design::material {
double IsotropicMaterial::DerivedPoissonRatio() const {
  return youngs_modulus_Pa / (2.0 * shear_modulus_Pa) - 1.0;
}

bool IsotropicMaterial::IsValid(std::string* error) const {
  if (!(std::isfinite(density_kg_m3) && density_kg_m3 > 0.0)) {
    return Fail(error, "density_kg_m3 must be positive");
  }
  if (!(std::isfinite(youngs_modulus_Pa) && youngs_modulus_Pa > 0.0)) {
    return Fail(error, "youngs_modulus_Pa must be positive");
  }
  if (!(std::isfinite(shear_modulus_Pa) && shear_modulus_Pa > 0.0)) {
    return Fail(error, "shear_modulus_Pa must be positive");
  }
  if (!(std::isfinite(loss_factor) && loss_factor >= 0.0)) {
    return Fail(error, "loss_factor must be non-negative");
  }
  const double nu = DerivedPoissonRatio();
  // Positive-definite isotropic elasticity: bulk and shear moduli positive, −1 < ν < 1/2.
  if (!(nu > -1.0 && nu < 0.5)) {
    return Fail(error, "shear_modulus_Pa: E/(2G) - 1 = " + std::to_string(nu) +
                           " is outside the isotropic range (-1, 0.5)");
  }
  if (poisson_ratio.has_value()) {
    const double stated = *poisson_ratio;
    if (!(stated > -1.0 && stated < 0.5)) {
      return Fail(error, "poisson_ratio must lie in (-1, 0.5)");
    }
    const double g_from_nu = youngs_modulus_Pa / (2.0 * (1.0 + stated));
    if (std::abs(g_from_nu - shear_modulus_Pa) > kPoissonConsistencyTolerance * shear_modulus_Pa) {
      return Fail(error, "poisson_ratio " + std::to_string(stated) +
                             " is inconsistent with E and G (E/(2G) - 1 = " + std::to_string(nu) +
                             ")");
    }
  }
  return true;
}

IsotropicMaterial MakeIsotropicFromPoisson(double density_kg_m3, double youngs_modulus_Pa,
                                           double poisson_ratio, double loss_factor) {
  IsotropicMaterial m;
  m.density_kg_m3 = density_kg_m3;
  m.youngs_modulus_Pa = youngs_modulus_Pa;
  m.shear_modulus_Pa = youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio));
  m.poisson_ratio = poisson_ratio;
  m.loss_factor = loss_factor;
  return m;
}

}  // namespace design::material
