// design/optimize/smooth.h: the log-sum-exp bracket max ≤ M_τ ≤ max + τ ln N, its limit τ → 0,
// its softmax gradient against central differences, and overflow safety.

#include "design/optimize/smooth.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/core/error.h"

namespace design::optimize {
namespace {

TEST(SmoothMax, BracketsTheMaximumAndConvergesToIt) {
  const Eigen::VectorXd v = (Eigen::VectorXd(5) << -0.3, 1.2, 0.7, 1.19, -2.0).finished();
  for (double tau : {1.0, 0.1, 1e-2, 1e-4}) {
    const double m = SmoothMax(v, tau);
    EXPECT_GE(m, 1.2);
    EXPECT_LE(m, 1.2 + tau * std::log(5.0) + 1e-15) << tau;
  }
  // Equal entries reach the upper bound exactly: M = v + τ ln N.
  EXPECT_NEAR(SmoothMax(Eigen::VectorXd::Constant(4, 2.0), 0.5), 2.0 + 0.5 * std::log(4.0), 1e-15);
  EXPECT_NEAR(SmoothMin(v, 1e-4), -2.0, 1e-12);
  // No overflow for values far beyond exp's range.
  EXPECT_NEAR(SmoothMax((Eigen::VectorXd(2) << 1e4, 0.0).finished(), 1.0), 1e4, 1e-12);
  EXPECT_TRUE(std::isnan(SmoothMax((Eigen::VectorXd(2) << 1.0, NAN).finished(), 1.0)));
  EXPECT_THROW(SmoothMax(v, 0.0), InputError);
}

TEST(SmoothMax, WeightsAreTheGradient) {
  const Eigen::VectorXd v = (Eigen::VectorXd(4) << 0.1, 0.4, 0.35, -0.2).finished();
  const double tau = 0.05;
  Eigen::VectorXd w;
  SmoothMax(v, tau, &w);
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  double worst = 0.0;
  const double h = 1e-6;
  for (int i = 0; i < 4; ++i) {
    Eigen::VectorXd p = v, m = v;
    p[i] += h;
    m[i] -= h;
    const double fd = (SmoothMax(p, tau) - SmoothMax(m, tau)) / (2 * h);
    worst = std::max(worst, std::abs(fd - w[i]));
  }
  std::printf("[ achieved ] softmax weights vs central differences: %.3e\n", worst);
  EXPECT_LE(worst, 1e-8);
}

}  // namespace
}  // namespace design::optimize
