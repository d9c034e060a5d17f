// GoldenSectionMaximize against closed-form maxima and the golden ratio's bracket reduction.
#include "design/core/golden_section.h"

#include <gtest/gtest.h>

#include <cmath>

namespace design {
namespace {

TEST(GoldenSection, FindsTheClosedFormMaximumAndShrinksTheBracketByTheGoldenRatio) {
  // f = -(x - 0.3)^2 + 2 on [0, 1]: maximum 2 at x = 0.3. After k iterations the bracket is
  // 0.618^(k+1) wide (the two first interior points already cut it once).
  constexpr int kIterations = 40;
  int evaluations = 0;
  auto f = [&](double x) {
    ++evaluations;
    return 2.0 - (x - 0.3) * (x - 0.3);
  };
  const GoldenSectionResult r =
      GoldenSectionMaximize(f, 0.0, 1.0, kIterations, [](double, double) { return false; });
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  EXPECT_NEAR(r.upper - r.lower, std::pow(ratio, kIterations), 1e-12);
  EXPECT_NEAR(r.x, 0.3, 1e-7);
  EXPECT_NEAR(r.value, 2.0, 1e-14);
  EXPECT_EQ(evaluations, kIterations + 2);  // one new evaluation per iteration
}

TEST(GoldenSection, StopsWhenTheBracketIsNarrowEnough) {
  // cos on [-1, 2]: maximum at 0; the bracket must contain it when the stopping rule fires.
  const GoldenSectionResult r =
      GoldenSectionMaximize([](double x) { return std::cos(x); }, -1.0, 2.0, 1000,
                            [](double lo, double hi) { return hi - lo <= 1e-6; });
  EXPECT_LE(r.upper - r.lower, 1e-6);
  EXPECT_GT(r.upper - r.lower, 1e-6 * 0.5);  // it stopped at the first bracket below 1e-6
  EXPECT_LE(r.lower, 0.0);
  EXPECT_GE(r.upper, 0.0);
  EXPECT_NEAR(r.x, 0.0, 1e-6);
}

}  // namespace
}  // namespace design
