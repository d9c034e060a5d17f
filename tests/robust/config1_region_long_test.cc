// Long validation (CTest label `long`, not in CI): the robust region traced on the coarse box
// (studies/robust/config1_pid_region.toml) against the full Table 4.4-scale box (50 speeds x
// 5 torques x 9 misalignments, each design refined at its own combination speeds, 20 modes).
// A design inside the coarse-box region must be robust on the full box too, and a design just
// outside it (k_p above the region, where the coarse box finds a 4061 RPM, 8 deg zone) must
// not be robust on either. About 3 min on 2 cores.

#include <gtest/gtest.h>

#include "design/core/units.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"

namespace design::robust {
namespace {

RobustStabilityResult OverOwnBox(const NcvAmbDriveline& d, double kp, double kd,
                                 const OperatingBox& base) {
  control::AxisControllerOptions c;  // Table 4.5's k_I = 1000
  c.pid.kp_A_m = kp;
  c.pid.kd_A_s_m = kd;
  const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), c);
  OperatingBox box = base;
  box.speeds_rad_s = RefineSpeedsAtCombinations(d, fb, base.speeds_rad_s);
  floquet::FloquetOptions o;
  o.multiplier_tolerance = 1e-6;  // as the study files
  return EvaluateRobustStabilityParallel(d, ComputeBoxKinematics(d, box, {2}), fb, o, {2});
}

TEST(ConfigOneRegionLong, CoarseBoxVerdictsHoldOnTheFullBox) {
  NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  const NcvAmbDriveline d(spec);
  OperatingBox coarse = DefaultBox(6, 1, 1);
  coarse.torques_N_m = {0.0, 2500.0};
  coarse.misalignments_rad = {0.0, 8.0 * units::kDegToRad};
  const OperatingBox full = DefaultBox(50, 5, 9);
  // Inside the traced region (k_p row 10000: k_d 1 ... 62.3).
  const RobustStabilityResult in_coarse = OverOwnBox(d, 10000, 30, coarse);
  const RobustStabilityResult in_full = OverOwnBox(d, 10000, 30, full);
  EXPECT_TRUE(in_coarse.robustly_stable);
  EXPECT_TRUE(in_full.robustly_stable) << "worst " << in_full.worst_exponent_per_s;
  EXPECT_GT(in_full.evaluated, 3000u);
  // Outside it (no k_p row from 42170 up is robust).
  const RobustStabilityResult out_coarse = OverOwnBox(d, 42170, 45, coarse);
  const RobustStabilityResult out_full = OverOwnBox(d, 42170, 45, full);
  EXPECT_FALSE(out_coarse.robustly_stable);
  EXPECT_FALSE(out_full.robustly_stable);
  EXPECT_LT(out_full.index, 1.0);
  EXPECT_GT(out_full.index, 0.99);  // a narrow zone, not a loss of levitation
}

}  // namespace
}  // namespace design::robust
