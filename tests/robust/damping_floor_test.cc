// FindBendingDampingFloor: the least-damped bending mode and whether the feedback moves it.
//  - on constructed summaries (the rule itself: nearest-frequency matching, the tolerance);
//  - on Configuration I under the Table 4.5 PID: the least-damped bending mode's damping is its
//    material damping, ζ = ξω/2 for C = ξK (ξ = 0.002/(2π·50 Hz) in ah64_config1.toml), a
//    closed form the AMB loop does not enter, and the gains do not move it.

#include <gtest/gtest.h>

#include <cmath>

#include "design/robust/ncv_amb_driveline.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"

namespace design::robust {
namespace {

std::vector<NominalMode> Summary(std::vector<std::pair<double, double>> f_zeta) {
  std::vector<NominalMode> out;
  out.push_back({"torsion", 5.0, 0.0001});  // never the bending minimum
  for (const auto& [f, z] : f_zeta) out.push_back({"bending", f, z});
  return out;
}

TEST(BendingDampingFloor, TheMinimumModeIsFollowedByFrequencyAndJudgedByTheTolerance) {
  const auto base = Summary({{40.0, 0.2}, {178.0, 0.0036}, {300.0, 0.05}});
  // The gains move the 40 and 300 Hz modes, not the 178 Hz one (which shifts by 0.5 Hz).
  auto unmoved = [](double s) {
    return Summary({{40.0 * s, 0.2 * s}, {178.5, 0.0036}, {300, 0.05 * s}});
  };
  BendingDampingFloor f = FindBendingDampingFloor(base, unmoved);
  ASSERT_TRUE(f.found);
  EXPECT_EQ(f.frequency_hz, 178.0);
  EXPECT_EQ(f.damping_ratio, 0.0036);
  EXPECT_EQ(f.scaled_min_ratio, 0.0036);
  EXPECT_EQ(f.scaled_max_ratio, 0.0036);
  EXPECT_TRUE(f.AtFloor());
  // Moved by 10 % with the gains: not a floor at 5 %, a floor at 20 %.
  auto moved = [](double s) { return Summary({{40.0, 0.2}, {178.0, s > 1 ? 0.00396 : 0.0036}}); };
  f = FindBendingDampingFloor(base, moved);
  EXPECT_NEAR(f.scaled_max_ratio, 0.00396, 1e-15);
  EXPECT_FALSE(f.AtFloor(0.05));
  EXPECT_TRUE(f.AtFloor(0.2));
  // A mode that turns overdamped under scaled gains is moved (ratio 1), even with another
  // bending mode left (40 Hz, too far to be the same mode).
  auto vanished = [](double s) {
    return s > 1 ? Summary({{40.0, 0.2}}) : Summary({{178.0, 0.0036}});
  };
  f = FindBendingDampingFloor(base, vanished);
  EXPECT_EQ(f.scaled_max_ratio, 1.0);
  EXPECT_FALSE(f.AtFloor());
  // No bending mode.
  EXPECT_FALSE(FindBendingDampingFloor(Summary({}), unmoved).found);
  EXPECT_FALSE(FindBendingDampingFloor(Summary({}), unmoved).AtFloor());
}

// Configuration I under Table 4.5: the least-damped bending mode is one the AMBs act on (the
// gains move its damping), above its material damping ξω/2. Before the modes were classified
// by energy the "least-damped bending mode" was the first axial (rod) mode at 178 Hz, whose
// 0.00356 is exactly ξω/2 and which no gain moves (ncv_amb_driveline_test); it is axial now.
TEST(BendingDampingFloor, ConfigurationOnesLeastDampedBendingModeIsMovedByTheGains) {
  const NcvAmbDriveline d(study::ConfigurationOneSpec());
  const control::AxisControllerOptions table45 = study::ConfigurationOneController();
  auto summary = [&](double s) {
    control::AxisControllerOptions c = table45;
    c.pid.kp_A_m *= s;
    c.pid.kd_A_s_m *= s;
    c.pid.ki_A_m_s *= s;
    return NominalModalSummary(d, control::UniformFeedback(d.ambs(), c));
  };
  const BendingDampingFloor f = FindBendingDampingFloor(summary(1.0), summary);
  ASSERT_TRUE(f.found);
  EXPECT_FALSE(f.AtFloor()) << f.scaled_min_ratio << " .. " << f.scaled_max_ratio;
  const double xi = 0.002 / (2 * M_PI * 50.0);  // C = ξK (the file's loss factor at 50 Hz)
  const double wd = 2 * M_PI * f.frequency_hz;
  const double wn = wd / std::sqrt(1 - f.damping_ratio * f.damping_ratio);
  EXPECT_GT(f.damping_ratio, 1.5 * xi * wn / 2) << "mode at " << f.frequency_hz << " Hz";
  // The axial mode is not among the bending modes.
  for (const NominalMode& m : summary(1.0)) {
    if (m.kind == "axial") EXPECT_GT(std::abs(m.frequency_hz - f.frequency_hz), 1.0);
  }
}

}  // namespace
}  // namespace design::robust
