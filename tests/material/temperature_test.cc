// Temperature law (thesis Eq. 5.3): unit conversion, round trip against a °F evaluation,
// valid range and rejection.

#include "design/material/temperature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "design/core/error.h"
#include "design/material/reference_data.h"

namespace design::material {
namespace {

TemperatureDependentMaterial Fmc() {
  TemperatureDependentMaterial m;
  m.density_kg_m3 = 1650.0;
  m.nominal_youngs_modulus_Pa = 12e9;
  m.nominal_shear_modulus_Pa = 14e9;
  m.nominal_stiffness_damping_s = 3e-4;
  m.nominal_temperature_K = reference::FmcNominalTemperature_K();
  m.sensitivity = reference::FmcTemperatureSensitivity();
  return m;
}

TEST(Temperature, Table52SensitivitiesConvertToPerKelvin) {
  // −0.0625 %/°F = −6.25e-4 per °F; one °F of deviation is 5/9 K, so per K it is ×9/5.
  const TemperatureSensitivity s = reference::FmcTemperatureSensitivity();
  EXPECT_NEAR(s.bending_stiffness_per_K, -6.25e-4 * 1.8, 1e-18);
  EXPECT_NEAR(s.torsion_stiffness_per_K, -2.0e-5 * 1.8, 1e-18);
  EXPECT_NEAR(s.damping_per_K, 1.25e-3 * 1.8, 1e-18);
  EXPECT_NEAR(reference::FmcNominalTemperature_K(), 302.594444444, 1e-8);
}

// The same physical deviation evaluated in kelvin by the library and in °F by hand with the
// table's per-°F numbers must agree.
TEST(Temperature, RoundTripAgainstFahrenheitEvaluation) {
  const TemperatureDependentMaterial m = Fmc();
  for (double dT_F : {-100.0, -37.5, 0.0, 12.0, 100.0}) {
    SCOPED_TRACE(dT_F);
    const MaterialState s = EvaluateMaterialState(m, dT_F * 5.0 / 9.0);
    EXPECT_NEAR(s.youngs_modulus_Pa / (12e9 * (1.0 - 6.25e-4 * dT_F)), 1.0, 1e-14);
    EXPECT_NEAR(s.shear_modulus_Pa / (14e9 * (1.0 - 2.0e-5 * dT_F)), 1.0, 1e-14);
    EXPECT_NEAR(s.stiffness_damping_s / (3e-4 * (1.0 + 1.25e-3 * dT_F)), 1.0, 1e-14);
    EXPECT_EQ(s.density_kg_m3, 1650.0);
  }
}

TEST(Temperature, ValidRangeIsWhereEveryFactorStaysPositive) {
  const TemperatureDependentMaterial m = Fmc();
  const TemperatureDeviationRange r = ValidTemperatureDeviationRange(m);
  // E vanishes at +1/(1.125e-3) K = +1600 °F; ξ at −1/(2.25e-3) K = −800 °F; G at +50000 °F.
  EXPECT_NEAR(r.highest_K, 1.0 / 1.125e-3, 1e-9);
  EXPECT_NEAR(r.lowest_K, -1.0 / 2.25e-3, 1e-9);
  EXPECT_THROW(EvaluateMaterialState(m, r.highest_K), InputError);
  EXPECT_THROW(EvaluateMaterialState(m, r.lowest_K - 1.0), InputError);
  EXPECT_NO_THROW(EvaluateMaterialState(m, 0.999 * r.highest_K));
  // The thesis's ±100 °F bound is well inside.
  EXPECT_TRUE(r.Contains(100.0 * 5.0 / 9.0));
  EXPECT_TRUE(r.Contains(-100.0 * 5.0 / 9.0));
  // Without damping the damping factor imposes no bound: both stiffness sensitivities are
  // negative, so nothing bounds δT from below.
  TemperatureDependentMaterial undamped = m;
  undamped.nominal_stiffness_damping_s = 0.0;
  EXPECT_EQ(ValidTemperatureDeviationRange(undamped).lowest_K,
            -std::numeric_limits<double>::infinity());
  // A torsion sensitivity stronger than the bending one takes over the upper bound.
  TemperatureDependentMaterial soft = m;
  soft.sensitivity.torsion_stiffness_per_K = -2e-3;
  EXPECT_NEAR(ValidTemperatureDeviationRange(soft).highest_K, 500.0, 1e-9);
}

TEST(Temperature, NominalStateIsNominal) {
  const MaterialState s = EvaluateMaterialState(Fmc(), 0.0);
  EXPECT_EQ(s.youngs_modulus_Pa, 12e9);
  EXPECT_EQ(s.shear_modulus_Pa, 14e9);
  EXPECT_EQ(s.stiffness_damping_s, 3e-4);
}

TEST(Temperature, IsotropicMaterialConversion) {
  IsotropicMaterial al = reference::Ah64Aluminium();
  al.loss_factor = 0.002;
  const TemperatureDependentMaterial m =
      MakeTemperatureDependent(al, 10.0, TemperatureSensitivity{}, 300.0);
  EXPECT_NEAR(m.nominal_stiffness_damping_s, 0.002 / (2.0 * 3.14159265358979323846 * 10.0), 1e-18);
  const TemperatureDeviationRange r = ValidTemperatureDeviationRange(m);
  EXPECT_FALSE(std::isfinite(r.lowest_K));
  EXPECT_FALSE(std::isfinite(r.highest_K));
}

TEST(Temperature, InvalidMaterialNamesTheField) {
  TemperatureDependentMaterial m = Fmc();
  m.nominal_shear_modulus_Pa = -1.0;
  std::string why;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("nominal_shear_modulus_Pa"), std::string::npos) << why;
  EXPECT_THROW(EvaluateMaterialState(m, 0.0), InputError);
}

}  // namespace
}  // namespace design::material
