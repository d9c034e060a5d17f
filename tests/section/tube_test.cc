// Tube section properties against thin-wall-exact closed forms, the thesis's shafting masses
// (Table 7.4) and Cowper's shear-coefficient limits.

#include "design/section/tube.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::section {
namespace {

constexpr double kPi = units::kPi;
constexpr double kRoundOff = 1e-13;

TEST(TubeSection, MatchesMeanRadiusClosedForms) {
  // With R the mean radius the annulus properties are exactly A = 2πRt and
  // I = πRt(R² + t²/4) (expand Ro = R + t/2, Ri = R − t/2).
  const TubeSection s{0.1143, 1.651e-3};
  const TubeProperties p = ComputeTubeProperties(s);
  const double r = 0.1143 / 2 - 1.651e-3 / 2, t = 1.651e-3;
  EXPECT_NEAR(p.mean_radius_m, r, 1e-16);
  EXPECT_NEAR(p.area_m2 / (2 * kPi * r * t), 1, kRoundOff);
  EXPECT_NEAR(p.second_moment_m4 / (kPi * r * t * (r * r + t * t / 4)), 1, kRoundOff);
  EXPECT_NEAR(p.polar_moment_m4 / (2 * kPi * r * t * (r * r + t * t / 4)), 1, kRoundOff);
  EXPECT_NEAR(p.inner_radius_m, 0.1143 / 2 - t, 1e-16);
}

TEST(TubeSection, SolidShaft) {
  const TubeSection s{9.525e-3, 9.525e-3 / 2};
  const TubeProperties p = ComputeTubeProperties(s);
  const double ro = 9.525e-3 / 2;
  EXPECT_FALSE(s.IsHollow());
  EXPECT_EQ(p.inner_radius_m, 0.0);
  EXPECT_NEAR(p.area_m2 / (kPi * ro * ro), 1, kRoundOff);
  EXPECT_NEAR(p.second_moment_m4 / (kPi * std::pow(ro, 4) / 4), 1, kRoundOff);
}

// Table 7.4: shafting mass 10.91 kg (AH-64 Configuration I: 2 × 3.335 m aluminium, ρ 2800) and
// 11.88 kg (Configuration II: 6.667 m FMC, ρ 1650, wall 3.089 mm). Configuration I agrees to
// rounding (10.911 kg); Configuration II comes out 11.872 kg, 0.07 % low (with the 4 × 0.772 =
// 3.088 mm ply stack, 11.868 kg): the thesis's inputs are rounded. Tolerance 0.1 %.
TEST(TubeSection, MassPerLengthReproducesTable74) {
  constexpr double kTable74Tolerance = 1e-3;
  const double config1 = MassPerLength(TubeSection{0.1143, 1.651e-3}, 2800.0) * 2 * 3.335;
  const double config2 = MassPerLength(TubeSection{0.1143, 3.089e-3}, 1650.0) * 6.667;
  EXPECT_NEAR(config1 / 10.91, 1, kTable74Tolerance) << config1;
  EXPECT_NEAR(config2 / 11.88, 1, kTable74Tolerance) << config2;
}

// Cowper (1966) hollow circle: solid limit 6(1+ν)/(7+6ν), thin limit 2(1+ν)/(4+3ν).
TEST(TubeSection, CowperShearCoefficientLimits) {
  for (double nu : {0.0, 0.3, 0.389, 0.5}) {
    SCOPED_TRACE(nu);
    EXPECT_NEAR(TimoshenkoShearCoefficient(TubeSection{0.01, 0.005}, nu),
                6 * (1 + nu) / (7 + 6 * nu), kRoundOff);
    const double thin = TimoshenkoShearCoefficient(TubeSection{1.0, 1e-7}, nu);
    EXPECT_NEAR(thin, 2 * (1 + nu) / (4 + 3 * nu), 1e-6);
  }
  // Thin tube at ν = 0.3: 2.6/4.9 = 0.5306, the "about 0.5" of rotordynamics codes.
  EXPECT_NEAR(TimoshenkoShearCoefficient(TubeSection{0.1143, 1.651e-3}, 0.3), 2.6 / 4.9, 2e-3);
  // An intermediate hand value: m = 0.5, ν = 0.3: 6·1.3·1.5625 / (8.8·1.5625 + 23.6·0.25).
  EXPECT_NEAR(TimoshenkoShearCoefficient(TubeSection{0.2, 0.05}, 0.3),
              6 * 1.3 * 1.5625 / (8.8 * 1.5625 + 23.6 * 0.25), kRoundOff);
  EXPECT_THROW(TimoshenkoShearCoefficient(TubeSection{0.1, 0.01}, 0.6), InputError);
}

TEST(TubeSection, RejectsBadGeometryNamingTheField) {
  std::string why;
  EXPECT_FALSE((TubeSection{0.1, 0.06}).IsValid(&why));
  EXPECT_NE(why.find("wall_thickness_m"), std::string::npos) << why;
  EXPECT_FALSE((TubeSection{-0.1, 0.01}).IsValid(&why));
  EXPECT_NE(why.find("outer_diameter_m"), std::string::npos) << why;
  EXPECT_FALSE((TubeSection{0.1, 0.0}).IsValid(&why));
  EXPECT_NE(why.find("wall_thickness_m"), std::string::npos) << why;
  EXPECT_THROW(ComputeTubeProperties(TubeSection{0.1, 0.06}), InputError);
  EXPECT_THROW(MassPerLength(TubeSection{0.1, 0.01}, 0.0), InputError);
}

}  // namespace
}  // namespace design::section
