#include "design/material/reference_data.h"

#include "design/core/units.h"

namespace design::material::reference {

OrthotropicPly FmcPly() {
  OrthotropicPly p;
  p.density_kg_m3 = 1650.0;
  p.longitudinal_modulus_Pa = 115.0 * units::kGigapascal;
  p.transverse_modulus_Pa = 0.275 * units::kGigapascal;
  p.in_plane_shear_modulus_Pa = 0.250 * units::kGigapascal;
  p.major_poisson_ratio = 0.38;
  p.longitudinal_loss_factor = 0.0011;
  p.transverse_loss_factor = 0.080;
  p.shear_loss_factor = 0.085;
  return p;
}

std::vector<double> FmcPlyAnglesRad() {
  return {45.0 * units::kDegToRad, -45.0 * units::kDegToRad, -90.0 * units::kDegToRad,
          90.0 * units::kDegToRad};
}

double FmcPlyThickness_m() { return 0.772 * units::kMillimetre; }

Layup FmcLayup() { return MakeLayup(FmcPly(), FmcPlyAnglesRad(), FmcPlyThickness_m()); }

TemperatureSensitivity FmcTemperatureSensitivity() {
  return SensitivityFromPercentPerDegF(-0.0625, -2.0e-3, 0.125);
}

double FmcNominalTemperature_K() { return units::FahrenheitToKelvin(85.0); }

IsotropicMaterial Ah64Aluminium() {
  IsotropicMaterial m;
  m.density_kg_m3 = 2800.0;
  m.youngs_modulus_Pa = 75.0 * units::kGigapascal;
  m.shear_modulus_Pa = 27.0 * units::kGigapascal;
  return m;
}

}  // namespace design::material::reference
