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
