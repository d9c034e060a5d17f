// MHAVC robust convergence σ and converged levels over a box (Configuration I, 9 modes):
//  - the same numbers for 1 and 2 threads;
//  - limits: a w_eff far above the squared gains of T_yu leaves the MHAVC inert (Λ → 0, U → 0,
//    the converged levels equal the PID-only ones); without misalignment and torque the
//    estimate is exact, so Λ = 0 for any weight, and w_eff = 0 cancels the vibration;
//  - a PID loop that does not levitate has no steady state anywhere: σ = ∞, every point counted.

#include "design/robust/avc_box.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/robust/amb_imbalance.h"
#include "design/study/configuration_one.h"

namespace design::robust {
namespace {

NcvAmbDrivelineSpec NineModes() {
  NcvAmbDrivelineSpec s = study::ConfigurationOneSpec();
  s.num_modes = 9;
  return s;
}

OperatingBox Box(bool aligned) {
  OperatingBox b;
  b.speeds_rad_s = {2000 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  b.torques_N_m = aligned ? std::vector<double>{0.0} : std::vector<double>{0.0, 2000.0};
  b.misalignments_rad =
      aligned ? std::vector<double>{0.0} : std::vector<double>{0.0, 4 * units::kPi / 180};
  return b;
}

AvcBoxResult Evaluate(const NcvAmbDriveline& d, const OperatingBox& box,
                      const control::AxisControllerOptions& pid, std::vector<AvcWeights> weights,
                      int threads, AvcEstimate estimate = AvcEstimate::kStandstillPlant) {
  AvcBoxOptions o;
  o.estimate = estimate;
  o.harmonic.num_harmonics = 2;
  o.weights = std::move(weights);
  return EvaluateAvcOverBox(d, ComputeBoxKinematics(d, box),
                            control::UniformFeedback(d.ambs(), pid),
                            ReferenceExcitation(d.fe_model(), {}), o, {threads});
}

TEST(AvcBox, SameNumbersForAnyThreadCount) {
  const NcvAmbDriveline d(NineModes());
  const std::vector<AvcWeights> w{{1.0, 1e-12}, {1.0, 1e-9}};
  const AvcBoxResult a = Evaluate(d, Box(false), {}, w, 1);
  const AvcBoxResult b = Evaluate(d, Box(false), {}, w, 2);
  ASSERT_EQ(a.points.size(), 8u);
  EXPECT_EQ(a.unsteady_points, 0u);
  EXPECT_EQ(a.sigma, b.sigma);
  EXPECT_EQ(a.worst_rms_vibration_m, b.worst_rms_vibration_m);
  EXPECT_EQ(a.worst_peak_current_A, b.worst_peak_current_A);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].spectral_radius, b.points[i].spectral_radius) << i;
  }
  // A larger effort weight slows the adaptation less aggressively: here it lowers σ.
  std::cout << "[ achieved ] sigma(1e-12) = " << a.sigma[0] << ", sigma(1e-9) = " << a.sigma[1]
            << "\n";
  EXPECT_LT(a.sigma[1], a.sigma[0]);
}

TEST(AvcBox, LimitsOfTheEffortWeight) {
  const NcvAmbDriveline d(NineModes());
  // Inert: w_eff = 1 m²/A² against gains ~1e-6 m/A.
  const AvcBoxResult inert = Evaluate(d, Box(false), {}, {{1.0, 1.0}}, 2);
  EXPECT_LT(inert.sigma[0], 1e-6);
  EXPECT_NEAR(inert.worst_rms_vibration_m[0] / inert.pid_worst_rms_vibration_m, 1.0, 1e-4);
  EXPECT_NEAR(inert.worst_peak_current_A[0] / inert.pid_worst_peak_current_A, 1.0, 1e-4);
  // Aligned, unloaded, the estimate the loop at the same speed: exact, so Λ = 0, and w_eff = 0
  // cancels the vibration.
  const AvcBoxResult exact =
      Evaluate(d, Box(true), {}, {{1.0, 0.0}, {1.0, 1e-9}}, 2, AvcEstimate::kNominalAtSpeed);
  EXPECT_LT(exact.sigma[0], 1e-8);
  EXPECT_LT(exact.sigma[1], 1e-8);
  EXPECT_LT(exact.worst_rms_vibration_m[0], 1e-6 * exact.pid_worst_rms_vibration_m);
  EXPECT_GT(exact.worst_rms_vibration_m[1], exact.worst_rms_vibration_m[0]);
}

TEST(AvcBox, NoLevitationMeansNoSteadyStateAnywhere) {
  const NcvAmbDriveline d(NineModes());
  control::AxisControllerOptions weak;
  weak.pid.kp_A_m = 1000;
  const AvcBoxResult r = Evaluate(d, Box(true), weak, {{}}, 1);
  EXPECT_EQ(r.unsteady_points, r.points.size());
  EXPECT_TRUE(std::isinf(r.sigma[0]));
  EXPECT_FALSE(r.points[0].message.empty());
  OperatingBox standing = Box(true);
  standing.speeds_rad_s = {0.0};
  EXPECT_THROW(Evaluate(d, standing, {}, {{}}, 1), InputError);
}

// The two readings of the thesis's estimate: at a crawl (10 RPM) the standstill plant and the
// loop at that speed give the same T̂ (the speed terms vanish); at 4815 RPM they differ by the
// gyroscopic and rotating-damping terms.
TEST(AvcBox, TheTwoEstimatesAgreeAtACrawlAndDifferAtSpeed) {
  const NcvAmbDriveline d(NineModes());
  const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), {});
  const analysis::SynchronousExcitation imb = ReferenceExcitation(d.fe_model(), {});
  AvcBoxOptions standstill, at_speed;
  standstill.harmonic.num_harmonics = at_speed.harmonic.num_harmonics = 2;
  at_speed.estimate = AvcEstimate::kNominalAtSpeed;
  auto gap = [&](double rpm) {
    const double w = rpm * units::kRpmToRadPerS;
    OperatingBox one;
    one.speeds_rad_s = {w};
    one.torques_N_m = one.misalignments_rad = {0.0};
    const HarmonicResponse a = EstimateResponses(d, fb, imb, one, standstill)[0];
    const HarmonicResponse b = EstimateResponses(d, fb, imb, one, at_speed)[0];
    EXPECT_TRUE(a.status.ok && b.status.ok);
    return (a.T_yu - b.T_yu).cwiseAbs().maxCoeff() / b.T_yu.cwiseAbs().maxCoeff();
  };
  const double crawl = gap(10), fast = gap(4815);
  std::cout << "[ achieved ] max |T-hat difference| / max: " << crawl << " at 10 RPM, " << fast
            << " at 4815 RPM\n";
  EXPECT_GT(fast, 1e-3);
  EXPECT_LT(crawl, 1e-2 * fast);
}

}  // namespace
}  // namespace design::robust
