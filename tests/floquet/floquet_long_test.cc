// Slow validation (label "long"): at 100 RPM the classical references need thousands of steps
// per period because their step is bounded by the stiffness (h rho(A) < 2.8) and T = 0.3 s.
#include <gtest/gtest.h>

#include "floquet/reference_check.h"

namespace design::floquet {
namespace {

TEST(DrivelineLong, EveryMethodAgreesWithTightReferenceAt100Rpm) {
  testing::CheckAgainstReference(100.0);
}

}  // namespace
}  // namespace design::floquet

namespace design::floquet {
namespace {

TEST(DrivelineLong, NcvShapedSystemAt100RpmEstimateIsHonest) {
  // The NCV-shaped system at 100 RPM reduces its Richardson error irregularly (R errors fall by
  // 64 and then by only 10 between successive doublings): the reported estimate must still
  // cover the true error against DOPRI 5(4) at rtol 1e-13 within 2x, and meet 1e-8.
  constexpr double kRequested = 1e-8, kEstimateHonesty = 2.0;
  const PreparedSystem sys(testing::DrivelineLikeLowRankSystem(46, 100.0, 16, 0.005));
  FloquetWorkspace ws(sys);
  FloquetOptions ref_o;
  ref_o.method = Method::kDormandPrince54;
  ref_o.dopri.relative_tolerance = 1e-13;
  ref_o.associate_nominal_modes = false;
  const FloquetResult ref = AnalyzeFloquet(sys, ref_o, &ws);
  ASSERT_EQ(ref.status, FloquetStatus::kConverged);
  FloquetOptions o;
  o.multiplier_tolerance = kRequested;
  const FloquetResult r = AnalyzeFloquet(sys, o, &ws);
  ASSERT_EQ(r.status, FloquetStatus::kConverged) << r.message;
  const double worst = MaxMultiplierDistance(ref, r, o.watch_radius);
  EXPECT_LT(worst, kRequested);
  EXPECT_LE(worst, kEstimateHonesty * r.estimated_multiplier_error);
  std::printf("[ worst ] low-rank 100 rpm %5d steps, |mu - mu_ref| = %.2e (est. %.1e)\n", r.steps,
              worst, r.estimated_multiplier_error);
}

}  // namespace
}  // namespace design::floquet
