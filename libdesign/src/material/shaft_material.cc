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
  const TemperatureDependentMaterial nominal = NominalConstants(material);
  ShaftMaterialState s;
  if (nominal.density_kg_m3 > 0) {
    const MaterialState t = EvaluateMaterialState(nominal, temperature_deviation_K);
    s.density_kg_m3 = t.density_kg_m3;
    s.youngs_modulus_Pa = t.youngs_modulus_Pa;
    s.shear_modulus_Pa = t.shear_modulus_Pa;
    s.stiffness_damping_s = t.stiffness_damping_s;
  } else {
    // A massless isotropic shaft (a valid beam, not a valid TemperatureDependentMaterial): the
    // same law, evaluated here.
    const TemperatureSensitivity& d = material.sensitivity;
    const double dT = temperature_deviation_K;
    DESIGN_THROW_UNLESS(std::isfinite(dT), "temperature_deviation_K must be finite");
    s.youngs_modulus_Pa = nominal.nominal_youngs_modulus_Pa * (1 + d.bending_stiffness_per_K * dT);
    s.shear_modulus_Pa = nominal.nominal_shear_modulus_Pa * (1 + d.torsion_stiffness_per_K * dT);
    s.stiffness_damping_s = nominal.nominal_stiffness_damping_s * (1 + d.damping_per_K * dT);
    DESIGN_THROW_UNLESS(
        s.youngs_modulus_Pa > 0 && s.shear_modulus_Pa > 0 && s.stiffness_damping_s >= 0,
        "temperature_deviation_K = " + std::to_string(dT) +
            " makes the linear law (Eq. 5.3) non-positive for material \"" + material.name + "\"");
  }
  s.temperature_deviation_K = temperature_deviation_K;
  s.wall_thickness_m = material.IsLaminate() ? material.layup.Thickness() : 0.0;
  return s;
}

}  // namespace design::material
