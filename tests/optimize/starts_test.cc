// design/optimize/starts.h: the Latin hypercube's one-point-per-stratum property, the Halton
// sequence's known first terms, and reproducibility from the seed.

#include "design/optimize/starts.h"

#include <gtest/gtest.h>

#include <set>

namespace design::optimize {
namespace {

TEST(Starts, LatinHypercubeHasOnePointPerStratum) {
  const int n = 17, dim = 4;
  const Eigen::MatrixXd p = LatinHypercube(n, dim, 7);
  for (int k = 0; k < dim; ++k) {
    std::set<int> strata;
    for (int j = 0; j < n; ++j) {
      ASSERT_GE(p(k, j), 0.0);
      ASSERT_LT(p(k, j), 1.0);
      strata.insert(static_cast<int>(p(k, j) * n));
    }
    EXPECT_EQ(static_cast<int>(strata.size()), n) << "coordinate " << k;
  }
  EXPECT_TRUE(LatinHypercube(n, dim, 7) == p);  // same seed, same points
  EXPECT_FALSE(LatinHypercube(n, dim, 8) == p);
}

TEST(Starts, HaltonIsTheRadicalInverseShifted) {
  // Unshifted Halton in base 2 and 3 starts 1/2, 1/4, 3/4 and 1/3, 2/3, 1/9; the shift is a
  // constant modulo 1, so differences between points are preserved modulo 1.
  const Eigen::MatrixXd p = ShiftedHalton(3, 2, 11);
  auto mod1 = [](double x) { return x - std::floor(x); };
  EXPECT_NEAR(mod1(p(0, 1) - p(0, 0)), mod1(0.25 - 0.5), 1e-15);
  EXPECT_NEAR(mod1(p(0, 2) - p(0, 0)), mod1(0.75 - 0.5), 1e-15);
  EXPECT_NEAR(mod1(p(1, 1) - p(1, 0)), mod1(2.0 / 3 - 1.0 / 3), 1e-15);
  EXPECT_NEAR(mod1(p(1, 2) - p(1, 0)), mod1(1.0 / 9 - 1.0 / 3), 1e-15);
}

}  // namespace
}  // namespace design::optimize
