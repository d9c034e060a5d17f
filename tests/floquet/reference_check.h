#pragma once
// Shared by the unit and long Floquet tests: every method against the DOPRI reference.
#include <gtest/gtest.h>

#include <cstdio>

#include "design/floquet/floquet.h"
#include "floquet/driveline_like_system.h"

namespace design::floquet::testing {

// 46 states, AMB pole ~ -1e4 1/s, 2 Omega and 4 Omega terms, descriptor E(t); every method
// with its default convergence control against DOPRI 5(4) at rtol 1e-13.
inline void CheckAgainstReference(double rpm) {
  constexpr double kTol = 1e-7;
  constexpr double kEstimateHonesty = 2.0;  // true error <= 2 x the reported estimate
  {
    const PreparedSystem sys(DrivelineLikeSystem(46, rpm));
    FloquetWorkspace ws(sys);
    FloquetOptions ref_o;
    ref_o.method = Method::kDormandPrince54;
    ref_o.dopri.relative_tolerance = 1e-13;
    const FloquetResult ref = AnalyzeFloquet(sys, ref_o, &ws);
    ASSERT_EQ(ref.status, FloquetStatus::kConverged);
    for (Method method : {Method::kExponentialRK4, Method::kLawson4, Method::kRungeKutta4,
                          Method::kMagnus4, Method::kAutomatic}) {
      FloquetOptions o;
      o.method = method;
      const FloquetResult r = AnalyzeFloquet(sys, o, &ws);
      ASSERT_EQ(r.status, FloquetStatus::kConverged) << r.message;
      const double worst = MaxMultiplierDistance(ref, r, o.watch_radius);
      EXPECT_LT(worst, kTol) << MethodName(method) << " at " << rpm << " rpm";
      // The estimate must not undersell the true error (Richardson's division by 15 is only
      // taken once the observed reduction confirms it).
      EXPECT_LE(worst, kEstimateHonesty * r.estimated_multiplier_error)
          << MethodName(method) << " at " << rpm << " rpm";
      std::printf("[ worst ] %4.0f rpm %-16s %6d steps, max |mu - mu_ref| = %.2e (est. %.1e)\n",
                  rpm, MethodName(method), r.steps, worst, r.estimated_multiplier_error);
    }
  }
}

}  // namespace design::floquet::testing
