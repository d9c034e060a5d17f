#include "design/material/temperature.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/core/validation.h"

namespace design::material {
namespace {

// Narrows [lo, hi] to where 1 + delta·dT > 0.
void Restrict(double delta, double* lo, double* hi) {
  if (delta > 0.0) *lo = std::max(*lo, -1.0 / delta);
  if (delta < 0.0) *hi = std::min(*hi, -1.0 / delta);
}
}  // namespace

TemperatureSensitivity SensitivityFromPercentPerDegF(double bending_stiffness_percent_per_degF,
                                                     double torsion_stiffness_percent_per_degF,
                                                     double damping_percent_per_degF) {
  TemperatureSensitivity s;
  s.bending_stiffness_per_K = units::PerDegFToPerKelvin(bending_stiffness_percent_per_degF / 100.0);
  s.torsion_stiffness_per_K = units::PerDegFToPerKelvin(torsion_stiffness_percent_per_degF / 100.0);
  s.damping_per_K = units::PerDegFToPerKelvin(damping_percent_per_degF / 100.0);
  return s;
}

bool TemperatureDependentMaterial::IsValid(std::string* error) const {
  if (!(std::isfinite(density_kg_m3) && density_kg_m3 > 0.0)) {
    return Fail(error, "density_kg_m3 must be positive");
  }
  if (!(std::isfinite(nominal_youngs_modulus_Pa) && nominal_youngs_modulus_Pa > 0.0)) {
    return Fail(error, "nominal_youngs_modulus_Pa must be positive");
  }
  if (!(std::isfinite(nominal_shear_modulus_Pa) && nominal_shear_modulus_Pa > 0.0)) {
    return Fail(error, "nominal_shear_modulus_Pa must be positive");
  }
  if (!(std::isfinite(nominal_stiffness_damping_s) && nominal_stiffness_damping_s >= 0.0)) {
    return Fail(error, "nominal_stiffness_damping_s must be non-negative");
  }
  if (!(std::isfinite(nominal_temperature_K) && nominal_temperature_K > 0.0)) {
    return Fail(error, "nominal_temperature_K must be positive");
  }
  if (!std::isfinite(sensitivity.bending_stiffness_per_K)) {
    return Fail(error, "sensitivity.bending_stiffness_per_K must be finite");
  }
  if (!std::isfinite(sensitivity.torsion_stiffness_per_K)) {
    return Fail(error, "sensitivity.torsion_stiffness_per_K must be finite");
  }
  if (!std::isfinite(sensitivity.damping_per_K)) {
    return Fail(error, "sensitivity.damping_per_K must be finite");
  }
  return true;
}

bool TemperatureDeviationRange::Contains(double temperature_deviation_K) const {
  return temperature_deviation_K > lowest_K && temperature_deviation_K < highest_K;
}

TemperatureDeviationRange ValidTemperatureDeviationRange(
    const TemperatureDependentMaterial& material) {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  Restrict(material.sensitivity.bending_stiffness_per_K, &lo, &hi);
  Restrict(material.sensitivity.torsion_stiffness_per_K, &lo, &hi);
  if (material.nominal_stiffness_damping_s > 0.0) {
    Restrict(material.sensitivity.damping_per_K, &lo, &hi);
  }
  return TemperatureDeviationRange{lo, hi};
}

MaterialState EvaluateMaterialState(const TemperatureDependentMaterial& material,
                                    double temperature_deviation_K) {
  std::string why;
  DESIGN_THROW_UNLESS(material.IsValid(&why), "invalid TemperatureDependentMaterial: " + why);
  const TemperatureDeviationRange range = ValidTemperatureDeviationRange(material);
  DESIGN_THROW_UNLESS(
      std::isfinite(temperature_deviation_K) && range.Contains(temperature_deviation_K),
      "temperature_deviation_K = " + std::to_string(temperature_deviation_K) +
          " is outside the range (" + std::to_string(range.lowest_K) + ", " +
          std::to_string(range.highest_K) + ") K where the linear law keeps E, G and xi positive");
  const double dT = temperature_deviation_K;
  const TemperatureSensitivity& d = material.sensitivity;
  MaterialState s;
  s.density_kg_m3 = material.density_kg_m3;
  s.youngs_modulus_Pa = material.nominal_youngs_modulus_Pa * (1.0 + d.bending_stiffness_per_K * dT);
  s.shear_modulus_Pa = material.nominal_shear_modulus_Pa * (1.0 + d.torsion_stiffness_per_K * dT);
  s.stiffness_damping_s = material.nominal_stiffness_damping_s * (1.0 + d.damping_per_K * dT);
  s.temperature_deviation_K = dT;
  return s;
}

TemperatureDependentMaterial MakeTemperatureDependent(const EquivalentWall& wall,
                                                      const TemperatureSensitivity& sensitivity,
                                                      double nominal_temperature_K) {
  TemperatureDependentMaterial m;
  m.density_kg_m3 = wall.density_kg_m3;
  m.nominal_youngs_modulus_Pa = wall.youngs_modulus_Pa;
  m.nominal_shear_modulus_Pa = wall.shear_modulus_Pa;
  m.nominal_stiffness_damping_s = wall.stiffness_damping_s;
  m.nominal_temperature_K = nominal_temperature_K;
  m.sensitivity = sensitivity;
  return m;
}

TemperatureDependentMaterial MakeTemperatureDependent(const IsotropicMaterial& material,
                                                      double damping_reference_frequency_Hz,
                                                      const TemperatureSensitivity& sensitivity,
                                                      double nominal_temperature_K) {
  std::string why;
  DESIGN_THROW_UNLESS(material.IsValid(&why), "invalid IsotropicMaterial: " + why);
  DESIGN_THROW_UNLESS(
      std::isfinite(damping_reference_frequency_Hz) && damping_reference_frequency_Hz > 0.0,
      "damping_reference_frequency_Hz must be positive");
  TemperatureDependentMaterial m;
  m.density_kg_m3 = material.density_kg_m3;
  m.nominal_youngs_modulus_Pa = material.youngs_modulus_Pa;
  m.nominal_shear_modulus_Pa = material.shear_modulus_Pa;
  m.nominal_stiffness_damping_s =
      material.loss_factor / (damping_reference_frequency_Hz * units::kHzToRadPerS);
  m.nominal_temperature_K = nominal_temperature_K;
  m.sensitivity = sensitivity;
  return m;
}

}  // namespace design::material
