// AMB force law and linearisation (thesis Eq. 2.69–2.72, 7.1) against finite differences of the
// nonlinear law and hand arithmetic on the Table 4.2 values.

#include "design/control/amb.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "control_test_util.h"
#include "design/core/error.h"

namespace design::control {
namespace {

// Central differences of a function whose terms are ~230 N with steps of 1 nm / 1 µA: truncation
// ~(h/g)² ≈ 4e-12, rounding ~1e-16·230 N / 1e-9 m ≈ 2e-5 N/m on 1.8e6 N/m. 1e-7 relative is safe.
constexpr double kFiniteDifferenceTolerance = 1e-7;

double CentralDx(const AmbOptions& amb, double x, double i, double h) {
  return (AmbForce(amb, x + h, i) - AmbForce(amb, x - h, i)) / (2.0 * h);
}
double CentralDi(const AmbOptions& amb, double x, double i, double h) {
  return (AmbForce(amb, x, i + h) - AmbForce(amb, x, i - h)) / (2.0 * h);
}

TEST(ControlAmb, Table42GainsByHand) {
  const AmbOptions amb;  // Table 4.2 defaults
  const AmbLinearization lin = LinearizeAmb(amb);
  // 4 · 9.1e-6 · 2.5² / (5e-4)³ = 2.275e-4 / 1.25e-10 = 1.82e6 N/m; 4 · 9.1e-6 · 2.5 / 2.5e-7 =
  // 364.
  EXPECT_NEAR(lin.position_stiffness_N_m, 1.82e6, 1e-9 * 1.82e6);
  EXPECT_NEAR(lin.current_gain_N_A, 364.0, 1e-9 * 364.0);
  EXPECT_EQ(lin.force_N, 0.0);
  // Eq. 7.1: 4 · 9.1e-6 · 6.25 / 2.5e-7 = 910 N, the value PARAMETERS.md warns about.
  EXPECT_NEAR(MaxForceAtBias(amb), 910.0, 1e-9 * 910.0);
  EXPECT_EQ(amb.peak_force_N, 445.0);  // kept as its own input
  EXPECT_NEAR(MaxControlCurrent(amb), 2.5, 1e-15);
}

TEST(ControlAmb, LinearisationMatchesFiniteDifferencesAtCentre) {
  AmbOptions amb;
  double worst = 0.0;
  for (double bias : {0.55, 1.0, 1.5, 2.5}) {
    amb.bias_current_A = bias;
    const AmbLinearization lin = LinearizeAmb(amb);
    const double kx_fd = CentralDx(amb, 0.0, 0.0, 1e-9);
    const double ki_fd = CentralDi(amb, 0.0, 0.0, 1e-6);
    EXPECT_NEAR(lin.position_stiffness_N_m, kx_fd, kFiniteDifferenceTolerance * kx_fd)
        << "bias " << bias;
    EXPECT_NEAR(lin.current_gain_N_A, ki_fd, kFiniteDifferenceTolerance * ki_fd) << "bias " << bias;
    EXPECT_NEAR(AmbForce(amb, 0.0, 0.0), 0.0, 1e-12);
    worst = std::max({worst, std::abs(lin.position_stiffness_N_m / kx_fd - 1.0),
                      std::abs(lin.current_gain_N_A / ki_fd - 1.0)});
  }
  testing::ReportAchieved("k_x, k_i vs central differences at centre (relative)", worst);
}

TEST(ControlAmb, OffCentreLinearisationMatchesFiniteDifferences) {
  const AmbOptions amb;
  const double points[][2] = {{1e-4, 0.3}, {-2e-4, -1.0}, {5e-5, 2.0}, {0.0, 1.2}};
  double worst = 0.0;
  for (const auto& pt : points) {
    const AmbLinearization lin = LinearizeAmbAt(amb, pt[0], pt[1]);
    const double kx_fd = CentralDx(amb, pt[0], pt[1], 1e-9);
    const double ki_fd = CentralDi(amb, pt[0], pt[1], 1e-6);
    EXPECT_NEAR(lin.position_stiffness_N_m, kx_fd, kFiniteDifferenceTolerance * std::abs(kx_fd));
    EXPECT_NEAR(lin.current_gain_N_A, ki_fd, kFiniteDifferenceTolerance * std::abs(ki_fd));
    EXPECT_DOUBLE_EQ(lin.force_N, AmbForce(amb, pt[0], pt[1]));
    worst = std::max({worst, std::abs(lin.position_stiffness_N_m / kx_fd - 1.0),
                      std::abs(lin.current_gain_N_A / ki_fd - 1.0)});
  }
  testing::ReportAchieved("k_x, k_i vs central differences off centre (relative)", worst);
  // At the centre the general linearisation is Eq. 2.72.
  const AmbLinearization c = LinearizeAmbAt(amb, 0.0, 0.0);
  EXPECT_NEAR(c.position_stiffness_N_m, LinearizeAmb(amb).position_stiffness_N_m, 1e-6);
  EXPECT_NEAR(c.current_gain_N_A, LinearizeAmb(amb).current_gain_N_A, 1e-12);
}

TEST(ControlAmb, ForceLawSymmetryAndMaxForce) {
  const AmbOptions amb;
  // Odd in (x, i) jointly: the bearing is symmetric.
  EXPECT_NEAR(AmbForce(amb, 1e-4, 0.7), -AmbForce(amb, -1e-4, -0.7), 1e-12);
  // Negative stiffness: a displacement towards a pole pulls further towards it.
  EXPECT_GT(AmbForce(amb, 1e-5, 0.0), 0.0);
  // F_max of Eq. 7.1 is the centred force with one coil at 2 i_bias, the other at zero.
  EXPECT_NEAR(AmbForce(amb, 0.0, amb.bias_current_A), MaxForceAtBias(amb), 1e-9);
}

TEST(ControlAmb, ValidationNamesTheField) {
  std::string error;
  AmbOptions amb;
  EXPECT_TRUE(amb.IsValid(&error));
  amb.backup_gap_m = 600e-6;
  EXPECT_FALSE(amb.IsValid(&error));
  EXPECT_NE(error.find("backup_gap_m"), std::string::npos);
  amb = AmbOptions{};
  amb.saturation_current_A = 2.0;
  EXPECT_FALSE(amb.IsValid(&error));
  EXPECT_NE(error.find("saturation_current_A"), std::string::npos);
  amb = AmbOptions{};
  amb.force_constant_N_m2_A2 = -1.0;
  EXPECT_FALSE(amb.IsValid(&error));
  EXPECT_NE(error.find("force_constant_N_m2_A2"), std::string::npos);
  EXPECT_THROW(LinearizeAmb(amb), InputError);
  EXPECT_THROW(AmbForce(AmbOptions{}, 6e-4, 0.0), InputError);  // beyond the gap
}

TEST(ControlAmb, ControlAxisRotation) {
  const double th = 45.0 * units::kDegToRad;
  const Eigen::Matrix2d r = ControlAxisRotation(th);
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
  // First row is b2 = (cos θ, sin θ): a pure +y displacement reads cos θ on b2 and −sin θ on b3.
  const Eigen::Vector2d xb = r * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(xb(0), std::cos(th), 1e-15);
  EXPECT_NEAR(xb(1), -std::sin(th), 1e-15);
}

}  // namespace
}  // namespace design::control
