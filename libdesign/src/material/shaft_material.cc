#include "design/material/shaft_material.h"

#include <cmath>

#include "design/core/error.h"

namespace design::material {
namespace {
bool Fail(std::string* error, const std::string& name, const std::string& message) {
  if (error != nullptr) *error = "material \"" + name + "\": " + message;
  return false;
}
}  // namespace

bool ShaftMaterial::IsValid(std::string* error) const {
  std::string why;
  if (IsLaminate()) {
    if (!layup.IsValid(&why)) return Fail(error, name, "layup: " + why);
    if (!wall_options.IsValid(&why)) return Fail(error, name, "wall_options: " + why);
    if (!ply_strain_allowables.IsValid(&why)) {
      return Fail(error, name, "ply_strain_allowables: " + why);
    }
  } else {
    if (!(std::isfinite(density_kg_m3) && density_kg_m3 >= 0)) {
      return Fail(error, name, "density_kg_m3 must be finite and >= 0");
    }
    if (!(std::isfinite(youngs_modulus_Pa) && youngs_modulus_Pa > 0)) {
      return Fail(error, name, "youngs_modulus_Pa must be finite and > 0");
    }
    if (!(std::isfinite(shear_modulus_Pa) && shear_modulus_Pa > 0)) {
      return Fail(error, name, "shear_modulus_Pa must be finite and > 0");
    }
    if (!(std::isfinite(stiffness_damping_s) && stiffness_damping_s >= 0)) {
      return Fail(error, name, "stiffness_damping_s must be finite and >= 0");
    }
  }
  if (!(std::isfinite(nominal_temperature_K) && nominal_temperature_K > 0)) {
    return Fail(error, name, "nominal_temperature_K must be finite and > 0");
  }
  if (!std::isfinite(sensitivity.bending_stiffness_per_K) ||
      !std::isfinite(sensitivity.torsion_stiffness_per_K) ||
      !std::isfinite(sensitivity.damping_per_K)) {
    return Fail(error, name, "the temperature sensitivities must be finite");
  }
  return true;
}

TemperatureDependentMaterial NominalConstants(const ShaftMaterial& material) {
  std::string why;
  DESIGN_THROW_UNLESS(material.IsValid(&why), why);
  if (material.IsLaminate()) {
    return MakeTemperatureDependent(ComputeEquivalentWall(material.layup, material.wall_options),
                                    material.sensitivity, material.nominal_temperature_K);
  }
  TemperatureDependentMaterial m;
  m.density_kg_m3 = material.density_kg_m3;
  m.nominal_youngs_modulus_Pa = material.youngs_modulus_Pa;
  m.nominal_shear_modulus_Pa = material.shear_modulus_Pa;
  m.nominal_stiffness_damping_s = material.stiffness_damping_s;
  m.nominal_temperature_K = material.nominal_temperature_K;
  m.sensitivity = material.sensitivity;
  return m;
}

ShaftMaterialState EvaluateShaftMaterial(const ShaftMaterial& material,
                                         double temperature_deviation_K) {
  // A massless shaft (ρ = 0) is a valid beam but not a valid TemperatureDependentMaterial; ρ
  // does not enter the law, so it is evaluated with a unit density and ρ put back.
  TemperatureDependentMaterial law = NominalConstants(material);
  const double density = law.density_kg_m3;
  if (density == 0.0) law.density_kg_m3 = 1.0;
  const MaterialState t = EvaluateMaterialState(law, temperature_deviation_K);
  ShaftMaterialState s;
  s.density_kg_m3 = density;
  s.youngs_modulus_Pa = t.youngs_modulus_Pa;
  s.shear_modulus_Pa = t.shear_modulus_Pa;
  s.stiffness_damping_s = t.stiffness_damping_s;
  s.temperature_deviation_K = temperature_deviation_K;
  s.wall_thickness_m = material.IsLaminate() ? material.layup.Thickness() : 0.0;
  return s;
}

}  // namespace design::material
