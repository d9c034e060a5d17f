// Input validation: every rejection names the offending field.

#include <gtest/gtest.h>

#include <string>

#include "design/core/error.h"
#include "design/material/isotropic.h"
#include "design/material/lamination.h"
#include "design/material/layup.h"
#include "design/material/reference_data.h"

namespace design::material {
namespace {

void ExpectInvalid(bool valid, const std::string& why, const std::string& field) {
  EXPECT_FALSE(valid);
  EXPECT_NE(why.find(field), std::string::npos) << "message '" << why << "' lacks " << field;
}

TEST(IsotropicMaterial, DerivesPoissonRatioAndChecksConsistency) {
  IsotropicMaterial al = reference::Ah64Aluminium();
  std::string why;
  EXPECT_TRUE(al.IsValid(&why)) << why;
  EXPECT_NEAR(al.DerivedPoissonRatio(), 75.0 / 54.0 - 1.0, 1e-15);  // 0.3889
  al.poisson_ratio = 0.33;  // E/(2(1+ν)) = 28.2 GPa vs G = 27 GPa: 4 % off
  ExpectInvalid(al.IsValid(&why), why, "poisson_ratio");
  al.poisson_ratio = 0.3889;
  EXPECT_TRUE(al.IsValid(&why)) << why;

  const IsotropicMaterial steel = MakeIsotropicFromPoisson(7900.0, 193e9, 0.29);
  EXPECT_TRUE(steel.IsValid(&why)) << why;
  EXPECT_NEAR(steel.shear_modulus_Pa, 193e9 / 2.58, 1e-3);

  IsotropicMaterial bad = al;
  bad.poisson_ratio.reset();
  bad.shear_modulus_Pa = 20e9;  // ν = 0.875: not an isotropic solid
  ExpectInvalid(bad.IsValid(&why), why, "shear_modulus_Pa");
  bad = al;
  bad.density_kg_m3 = 0.0;
  ExpectInvalid(bad.IsValid(&why), why, "density_kg_m3");
  bad = al;
  bad.loss_factor = -0.01;
  ExpectInvalid(bad.IsValid(&why), why, "loss_factor");
}

TEST(OrthotropicPly, ThermodynamicBoundOnMajorPoissonRatio) {
  OrthotropicPly p = reference::FmcPly();
  std::string why;
  EXPECT_TRUE(p.IsValid(&why)) << why;
  // Read as the MINOR ratio, 0.38 would make ν12 = 0.38·E1/E2 = 159 > sqrt(E1/E2) = 20.4.
  p.major_poisson_ratio = 0.38 * p.longitudinal_modulus_Pa / p.transverse_modulus_Pa;
  ExpectInvalid(p.IsValid(&why), why, "major_poisson_ratio");
  p = reference::FmcPly();
  p.transverse_modulus_Pa = 0.0;
  ExpectInvalid(p.IsValid(&why), why, "transverse_modulus_Pa");
  p = reference::FmcPly();
  p.shear_loss_factor = -1.0;
  ExpectInvalid(p.IsValid(&why), why, "shear_loss_factor");
}

TEST(Layup, NamesTheBadPly) {
  Layup l = reference::FmcLayup();
  std::string why;
  EXPECT_TRUE(l.IsValid(&why)) << why;
  EXPECT_NEAR(l.Thickness(), 4 * 0.772e-3, 1e-15);
  EXPECT_NEAR(l.Density(), 1650.0, 1e-12);
  l.plies[2].thickness_m = 0.0;
  ExpectInvalid(l.IsValid(&why), why, "plies[2].thickness_m");
  EXPECT_THROW(ComputeLaminateStiffness(l), InputError);
  l = reference::FmcLayup();
  l.plies[1].material.longitudinal_modulus_Pa = -1.0;
  ExpectInvalid(l.IsValid(&why), why, "plies[1].material.longitudinal_modulus_Pa");
  ExpectInvalid(Layup{}.IsValid(&why), why, "plies");
}

}  // namespace
}  // namespace design::material
