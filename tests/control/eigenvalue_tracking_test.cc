// TrackEigenvalueBranches on constructed sequences whose branches are known by construction:
// two smooth branches given in shuffled order, a branch that ends, one that appears, and a jump
// too large to be the same mode.

#include "design/control/eigenvalue_tracking.h"

#include <gtest/gtest.h>

#include <cmath>

namespace design::control {
namespace {

using C = std::complex<double>;

TEST(EigenvalueTracking, FollowsShuffledBranchesEndsAndStartsThem) {
  std::vector<std::vector<C>> samples;
  for (int s = 0; s < 5; ++s) {
    std::vector<C> now{C(-0.2, 20.0 - 0.5 * s), C(-0.1, 10.0 + s)};  // b, a (shuffled)
    if (s % 2 == 1) std::swap(now[0], now[1]);
    if (s >= 2) now.push_back(C(-1.0, 50.0));  // appears at sample 2
    samples.push_back(now);
  }
  samples[3].erase(samples[3].begin() + (samples[3][0].imag() < 15 ? 1 : 0));  // b ends at 3
  samples[4].erase(samples[4].begin());                                        // (b again)
  samples[4].push_back(C(-0.1, 500.0));  // far from everything: a branch of its own
  const std::vector<std::vector<C>> br = TrackEigenvalueBranches(samples);
  ASSERT_EQ(br.size(), 4u);
  for (const auto& b : br) ASSERT_EQ(b.size(), 5u);
  for (int s = 0; s < 3; ++s) EXPECT_EQ(br[0][s], C(-0.2, 20.0 - 0.5 * s)) << s;  // b
  EXPECT_TRUE(std::isnan(br[0][3].real()));
  EXPECT_TRUE(std::isnan(br[0][4].real()));  // ended branches are not resumed
  for (int s = 0; s < 5; ++s) EXPECT_EQ(br[1][s], C(-0.1, 10.0 + s)) << s;  // a
  EXPECT_TRUE(std::isnan(br[2][1].real()));
  EXPECT_EQ(br[2][2], C(-1.0, 50.0));
  EXPECT_EQ(br[3][4], C(-0.1, 500.0));
  EXPECT_TRUE(std::isnan(br[3][3].real()));
}

}  // namespace
}  // namespace design::control
