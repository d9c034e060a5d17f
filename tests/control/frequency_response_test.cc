// Frequency responses: the Hessenberg evaluation against a dense solve, the per-axis sensitivity
// against 1/(1 + L) with L built from transfer functions directly (single loop) or from an
// independently opened loop (coupled rotor), and the ISO 14839-3 zone letters.

#include "design/control/frequency_response.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <cstdio>
#include <random>

#include "control_test_util.h"
#include "design/core/units.h"
#include "rigid_rotor_fixture.h"

namespace design::control {
namespace {
using Complex = std::complex<double>;
constexpr double kTwoPi = 2.0 * units::kPi;
// Both sides are O(n²…n³) flops on well-scaled matrices; 1e-9 relative leaves room for the
// closed-loop matrices' spread of scales (1 … 1e7).
constexpr double kResponseTolerance = 1e-9;

TEST(ControlFrequencyResponse, HessenbergMatchesDenseSolve) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 30;
  Eigen::MatrixXd e = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return u(rng); });
  e += n * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return 100.0 * u(rng); });
  const Eigen::MatrixXd b = Eigen::MatrixXd::NullaryExpr(n, 3, [&]() { return u(rng); });
  const Eigen::MatrixXd c = Eigen::MatrixXd::NullaryExpr(2, n, [&]() { return u(rng); });
  const Eigen::MatrixXd d = Eigen::MatrixXd::NullaryExpr(2, 3, [&]() { return u(rng); });
  const std::vector<double> w = LogSpace(0.1, 1e4, 37);
  const std::vector<Eigen::MatrixXcd> g = DescriptorFrequencyResponse(e, a, b, c, d, w);
  double worst = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXcd pencil = Complex(0.0, w[k]) * e.cast<Complex>() - a.cast<Complex>();
    const Eigen::MatrixXcd ref =
        c.cast<Complex>() * pencil.fullPivLu().solve(b.cast<Complex>()) + d.cast<Complex>();
    worst = std::max(worst, (g[k] - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, kResponseTolerance);
  testing::ReportAchieved("balanced Hessenberg vs dense LU", worst);
}

TEST(ControlFrequencyResponse, SingleLoopSensitivityIsOneOverOnePlusL) {
  // Point mass on one AMB (axes decoupled), a full rig-like chain.
  const double m = 0.9;
  SecondOrderPlant plant;
  plant.mass = m * Eigen::MatrixXd::Identity(2, 2);
  plant.stiffness = Eigen::MatrixXd::Zero(2, 2);
  std::vector<AmbPlacement> ambs(1);
  ambs[0].amb.bias_current_A = 1.0;
  ambs[0].actuator_rows = ambs[0].sensor_rows = Eigen::MatrixXd::Identity(2, 2);
  AxisControllerOptions opt;
  opt.pid = {5000.0, 4.0, 1000.0, 0.0};
  opt.delay = PadeDelayOptions{1.5e-4, 2};
  opt.low_pass = SecondOrderLowPassOptions{800.0, 0.707};
  opt.lead_lag = LeadLagOptions{100.0, 200.0};
  opt.amplifier = FirstOrderLowPassOptions{550.0};
  const ClosedLoop loop = AssembleClosedLoop(plant, UniformFeedback(ambs, opt));
  const std::vector<double> w = LogSpace(kTwoPi * 1.0, kTwoPi * 5e3, 200);
  const SensitivityResult sens = AxisSensitivities(loop, w);
  ASSERT_EQ(sens.axes.size(), 2u);

  const double kx = 4.0 * 9.1e-6 * 1.0 / std::pow(500e-6, 3);
  const double ki = 4.0 * 9.1e-6 * 1.0 / std::pow(500e-6, 2);
  const double wn = kTwoPi * 800.0, wz = kTwoPi * 100.0, wp = kTwoPi * 200.0;
  const double wa = kTwoPi * 550.0, tau = 1.5e-4;
  double worst_s = 0.0;
  double worst_l = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Complex s(0.0, w[k]);
    const Complex p = s * tau;
    const Complex controller = (1.0 - p / 2.0 + p * p / 12.0) / (1.0 + p / 2.0 + p * p / 12.0) *
                               wn * wn / (s * s + 2.0 * 0.707 * wn * s + wn * wn) * (1.0 + s / wz) /
                               (1.0 + s / wp) * -(5000.0 + 1000.0 / s + 4.0 * s);
    const Complex loop_gain = -controller * (wa / (s + wa)) * ki / (m * s * s - kx);
    const Complex s_ref = 1.0 / (1.0 + loop_gain);
    for (int j = 0; j < 2; ++j) {
      worst_s = std::max(worst_s, std::abs(sens.axes[j].sensitivity[k] - s_ref) / std::abs(s_ref));
      worst_l =
          std::max(worst_l, std::abs(sens.axes[j].loop_gain[k] - loop_gain) / std::abs(loop_gain));
    }
  }
  EXPECT_LT(worst_s, kResponseTolerance);
  EXPECT_LT(worst_l, 1e-7);  // L = 1/S − 1 loses digits where |S| ≈ 1 and |L| is small
  testing::ReportAchieved("single-loop S vs 1/(1 + L) from transfer functions", worst_s);
  testing::ReportAchieved("single-loop L vs transfer functions", worst_l);
  std::printf("[ achieved ] rig-like chain: %s", sens.BriefReport().c_str());
  EXPECT_GT(sens.worst_peak_magnitude, 1.0);
}

TEST(ControlFrequencyResponse, CoupledSensitivityAgainstIndependentlyOpenedLoop) {
  testing::RigidRotor r;
  r.sensor_offset_m[0] = -0.0254;
  r.sensor_offset_m[1] = 0.0254;
  r.axis_angle_rad = 45.0 * units::kDegToRad;
  const SecondOrderPlant plant = testing::RigidRotorPlant(r);
  AxisControllerOptions opt;
  opt.pid = {15000.0, 175.0, 1000.0, 0.0};
  opt.amplifier = FirstOrderLowPassOptions{550.0};
  opt.lead_lag = LeadLagOptions{100.0, 200.0};
  const AmbFeedback fb = UniformFeedback(testing::RigidRotorAmbs(r), opt);
  const ClosedLoop loop = AssembleClosedLoop(plant, fb);
  const std::vector<double> w = LogSpace(kTwoPi * 2.0, kTwoPi * 3e3, 120);
  const SensitivityResult sens = AxisSensitivities(loop, w);
  for (int j = 0; j < 4; ++j) {
    // Open axis j only (its controller output set to zero), keep the others closed, and take the
    // plant it sees: command u_j → sensor y_j.
    AmbFeedback open = fb;
    open.axes[j].controller = StaticGain(0.0);
    const ClosedLoop ol = AssembleClosedLoop(plant, open);
    const std::vector<Eigen::MatrixXcd> gjj =
        DescriptorFrequencyResponse(ol.E, ol.A, ol.B_u.col(j), ol.C_y.row(j), Eigen::MatrixXd(), w);
    double worst = 0.0;
    for (std::size_t k = 0; k < w.size(); ++k) {
      const Complex l = -Evaluate(fb.axes[j].controller, Complex(0.0, w[k])) * gjj[k](0, 0);
      const Complex s_ref = 1.0 / (1.0 + l);
      worst = std::max(worst, std::abs(sens.axes[j].sensitivity[k] - s_ref) / std::abs(s_ref));
    }
    EXPECT_LT(worst, kResponseTolerance) << "axis " << j;
    testing::ReportAchieved("coupled S, axis " + std::to_string(j) + " vs opened loop", worst);
  }
}

// FindSensitivityPeak on a 25-point grid against the maximum of a dense 200 000-point grid over
// the same band (a reference that samples every resonance finely); a grid that stops below the
// peak reports it as a lower bound at the grid end.
TEST(ControlFrequencyResponse, RefinedSensitivityPeakIsTheDenseGridMaximum) {
  testing::RigidRotor r;
  r.sensor_offset_m[0] = -0.0254;
  r.sensor_offset_m[1] = 0.0254;
  const SecondOrderPlant plant = testing::RigidRotorPlant(r);
  AxisControllerOptions opt;
  opt.pid = {15000.0, 175.0, 1000.0, 0.0};
  opt.amplifier = FirstOrderLowPassOptions{150.0};  // the lag makes a peak inside the band
  const ClosedLoop loop =
      AssembleClosedLoop(plant, UniformFeedback(testing::RigidRotorAmbs(r), opt));
  const std::vector<double> coarse = LogSpace(kTwoPi * 1.0, kTwoPi * 2e3, 25);
  const RefinedSensitivityPeak p = FindSensitivityPeak(loop, coarse);
  const SensitivityResult dense =
      AxisSensitivities(loop, LogSpace(kTwoPi * 1.0, kTwoPi * 2e3, 200000));
  EXPECT_FALSE(p.at_grid_end);
  EXPECT_NEAR(p.magnitude, dense.worst_peak_magnitude, 1e-6 * dense.worst_peak_magnitude);
  const double coarse_max = AxisSensitivities(loop, coarse).worst_peak_magnitude;
  EXPECT_GT(p.magnitude - coarse_max, 1e-4 * coarse_max)
      << "the coarse grid alone misses the peak (else the test proves nothing)";
  std::printf("[ achieved ] peak %.6f at %.2f Hz; the 25-point grid's maximum %.6f\n", p.magnitude,
              p.omega_rad_s / kTwoPi, coarse_max);
  testing::ReportAchieved("refined peak vs 200k-point grid",
                          std::abs(p.magnitude / dense.worst_peak_magnitude - 1));
  // A band that ends below the resonance: the maximum is its last point, flagged.
  const std::vector<double> low = LogSpace(kTwoPi * 1.0, 0.5 * p.omega_rad_s, 40);
  const RefinedSensitivityPeak q = FindSensitivityPeak(loop, low);
  EXPECT_TRUE(q.at_grid_end);
  EXPECT_LT(q.magnitude, p.magnitude);
}

TEST(ControlFrequencyResponse, IsoZones) {
  EXPECT_EQ(IsoZoneLetter(IsoSensitivityZone(2.9)), 'A');
  EXPECT_EQ(IsoZoneLetter(IsoSensitivityZone(3.0)), 'A');
  EXPECT_EQ(IsoZoneLetter(IsoSensitivityZone(3.01)), 'B');
  EXPECT_EQ(IsoZoneLetter(IsoSensitivityZone(4.0)), 'B');
  EXPECT_EQ(IsoZoneLetter(IsoSensitivityZone(4.5)), 'C');
  EXPECT_EQ(IsoZoneLetter(IsoSensitivityZone(5.0)), 'C');
  EXPECT_EQ(IsoZoneLetter(IsoSensitivityZone(5.2)), 'D');
}

}  // namespace
}  // namespace design::control
