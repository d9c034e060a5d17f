// Static levitation limit against closed forms: k_p = k_x/k_i for collocated bearings, and the two
// singular gains of a non-collocated rigid rotor.

#include "design/control/levitation.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "control_test_util.h"
#include "design/control/closed_loop_modes.h"
#include "design/core/units.h"
#include "rigid_rotor_fixture.h"

namespace design::control {
namespace {
// Generalised eigenvalues of a well-scaled 1…4 dimensional pencil.
constexpr double kGainTolerance = 1e-9;

TEST(ControlLevitation, PointMassLimitIsKxOverKi) {
  std::vector<AmbPlacement> ambs(1);
  ambs[0].amb.control_axis_angle_rad = 45.0 * units::kDegToRad;
  ambs[0].actuator_rows = ambs[0].sensor_rows = Eigen::MatrixXd::Identity(2, 2);
  const LevitationLimit lim = FindLevitationLimit(Eigen::MatrixXd::Zero(2, 2), ambs);
  const AmbLinearization g = LinearizeAmb(ambs[0].amb);
  const double ref = g.position_stiffness_N_m / g.current_gain_N_A;  // 5000 A/m for Table 4.2
  ASSERT_EQ(lim.status, LevitationLimit::Status::kFound) << lim.message;
  EXPECT_NEAR(lim.kp_A_m, ref, kGainTolerance * ref);
  EXPECT_NEAR(ref, 5000.0, 1e-9);
  testing::ReportAchieved("point-mass limit vs k_x/k_i", std::abs(lim.kp_A_m / ref - 1.0));
  // K_s positive definite just above, indefinite just below.
  const Eigen::MatrixXd above = StaticStiffness(Eigen::MatrixXd::Zero(2, 2), ambs, 1.001 * ref);
  const Eigen::MatrixXd below = StaticStiffness(Eigen::MatrixXd::Zero(2, 2), ambs, 0.999 * ref);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(above).eigenvalues().minCoeff(), 0.0);
  EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(below).eigenvalues().minCoeff(), 0.0);
}

TEST(ControlLevitation, CollocatedRigidRotorWithFreeTorsion) {
  // Rigid rotor plus a free torsion coordinate the radial AMBs cannot restrain.
  testing::RigidRotor r;
  std::vector<AmbPlacement> ambs = testing::RigidRotorAmbs(r);
  for (AmbPlacement& p : ambs) {
    p.actuator_rows.conservativeResize(2, 5);
    p.actuator_rows.col(4).setZero();
    p.sensor_rows = p.actuator_rows;
  }
  const LevitationLimit lim = FindLevitationLimit(Eigen::MatrixXd::Zero(5, 5), ambs);
  ASSERT_EQ(lim.status, LevitationLimit::Status::kFound) << lim.message;
  EXPECT_EQ(lim.num_unrestrained_directions, 1);
  EXPECT_NEAR(lim.kp_A_m, 5000.0, kGainTolerance * 5000.0);
  testing::ReportAchieved("collocated rotor limit vs k_x/k_i", std::abs(lim.kp_A_m / 5000.0 - 1.0));
  // A stiff passive support on top makes feedback unnecessary.
  Eigen::MatrixXd k = 1e8 * Eigen::MatrixXd::Identity(5, 5);
  k(4, 4) = 0.0;
  EXPECT_EQ(FindLevitationLimit(k, ambs).status, LevitationLimit::Status::kPositiveAtZero);
}

TEST(ControlLevitation, NonCollocatedRigidRotorClosedForm) {
  // One plane reduces to K_s = T_aᵀ (g T_s − k_x T_a), g = k_p k_i, singular at g = k_x and at
  // g = k_x (a2 − a1)/(s2 − s1). Inboard sensors (s2 − s1 < a2 − a1) make the second the larger.
  testing::RigidRotor r;
  r.sensor_offset_m[0] = 0.0254;
  r.sensor_offset_m[1] = -0.0254;
  r.axis_angle_rad = 30.0 * units::kDegToRad;
  const std::vector<AmbPlacement> ambs = testing::RigidRotorAmbs(r);
  const LevitationLimit lim = FindLevitationLimit(Eigen::MatrixXd::Zero(4, 4), ambs);
  ASSERT_EQ(lim.status, LevitationLimit::Status::kFound) << lim.message;
  const AmbLinearization g = LinearizeAmb(ambs[0].amb);
  const double a_span = r.actuator_x_m[1] - r.actuator_x_m[0];
  const double s_span = a_span + r.sensor_offset_m[1] - r.sensor_offset_m[0];
  const double kp1 = g.position_stiffness_N_m / g.current_gain_N_A;
  const double kp2 = kp1 * a_span / s_span;
  ASSERT_GT(kp2, kp1);
  EXPECT_NEAR(lim.kp_A_m, kp2, kGainTolerance * kp2);
  // Both singular gains, once per plane.
  ASSERT_EQ(lim.singular_gains_A_m.size(), 4u);
  EXPECT_NEAR(lim.singular_gains_A_m[0], kp1, kGainTolerance * kp1);
  EXPECT_NEAR(lim.singular_gains_A_m[1], kp1, kGainTolerance * kp1);
  EXPECT_NEAR(lim.singular_gains_A_m[3], kp2, kGainTolerance * kp2);
  testing::ReportAchieved("non-collocated limit vs k_x (a2 - a1)/(k_i (s2 - s1))",
                          std::abs(lim.kp_A_m / kp2 - 1.0));
  std::printf("[ achieved ] non-collocated limits: %.2f A/m (collocated %.2f A/m)\n", kp2, kp1);
}

// Second method: the static limit is where the PD closed loop's real pole crosses zero.
TEST(ControlLevitation, StaticLimitIsWhereTheClosedLoopDiverges) {
  testing::RigidRotor r;
  r.sensor_offset_m[0] = 0.0254;
  r.sensor_offset_m[1] = -0.0254;
  const SecondOrderPlant plant = testing::RigidRotorPlant(r);
  const std::vector<AmbPlacement> ambs = testing::RigidRotorAmbs(r);
  const double kp_limit = FindLevitationLimit(Eigen::MatrixXd::Zero(4, 4), ambs).kp_A_m;
  auto abscissa = [&](double kp) {
    AxisControllerOptions opt;
    opt.pid = {kp, 20.0, 0.0, 0.0};
    return SpectralAbscissa(AssembleClosedLoop(plant, UniformFeedback(ambs, opt)));
  };
  const double below = abscissa(0.999 * kp_limit);
  const double above = abscissa(1.001 * kp_limit);
  EXPECT_GT(below, 0.0);
  EXPECT_LT(above, 0.0);
  std::printf("[ achieved ] spectral abscissa at 0.999 / 1.001 x limit: %.3e / %.3e 1/s\n", below,
              above);
}

}  // namespace
}  // namespace design::control
