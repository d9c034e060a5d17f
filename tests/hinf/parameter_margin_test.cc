// Real-parameter stability margins of A + δ A_T (design/hinf/parameter_margin.h), against
// closed forms on a damped oscillator x'' + 2ζx' + x = 0:
//  - δ on the damping (A_T = e2 e2ᵀ): unstable from δ = 2ζ exactly; no loss for δ < 0; the
//    small-gain bound 1/‖s/(s² + 2ζs + 1)‖∞ = 2ζ is tight here;
//  - δ on the stiffness (A_T = −e2 e1ᵀ): divergence at δ = −1; the bound
//    1/‖1/(s² + 2ζs + 1)‖∞ = 2ζ√(1 − ζ²) is far below it (a real scalar is not a complex block);
//  - random stable systems with a rank-2 A_T: bound ≤ both exact margins, and every margin is
//    confirmed by the direct eigenvalue check just inside (stable) and just outside (unstable).

#include "design/hinf/parameter_margin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "design/core/error.h"
#include "design/hinf/state_space.h"

namespace design::hinf {
namespace {

constexpr double kMarginTolerance = 1e-6;  // relative (bisection to 1e-8)

Eigen::MatrixXd Oscillator(double zeta) {
  return (Eigen::MatrixXd(2, 2) << 0, 1, -1, -2 * zeta).finished();
}

TEST(RealParameterMargin, DampingPerturbationLosesStabilityAtTwoZeta) {
  const double zeta = 0.05;
  const Eigen::MatrixXd AT = (Eigen::MatrixXd(2, 2) << 0, 0, 0, 1).finished();
  const ParameterMarginResult r = RealParameterMargin(Oscillator(zeta), AT);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.upper_margin, 2 * zeta, kMarginTolerance * 2 * zeta);
  EXPECT_TRUE(std::isinf(r.lower_margin));
  EXPECT_NEAR(r.small_gain_bound, 2 * zeta, 1e-8 * 2 * zeta);
  EXPECT_EQ(r.factor_rank, 1);
  EXPECT_LT(r.upper_inside_abscissa, 0.0);
  EXPECT_GE(r.upper_outside_abscissa, 0.0);
}

TEST(RealParameterMargin, StiffnessPerturbationShowsTheSmallGainBoundIsConservative) {
  const double zeta = 0.05;
  const Eigen::MatrixXd AT = (Eigen::MatrixXd(2, 2) << 0, 0, -1, 0).finished();
  const ParameterMarginResult r = RealParameterMargin(Oscillator(zeta), AT);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.lower_margin, 1.0, kMarginTolerance);
  EXPECT_TRUE(std::isinf(r.upper_margin));
  const double bound = 2 * zeta * std::sqrt(1 - zeta * zeta);
  EXPECT_NEAR(r.small_gain_bound, bound, 1e-8 * bound);
  EXPECT_LT(r.lower_inside_abscissa, 0.0);
  EXPECT_GE(r.lower_outside_abscissa, 0.0);
}

TEST(RealParameterMargin, RandomSystemsAreBoundedAndConfirmedByDirectChecks) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 6 + trial;
    Eigen::MatrixXd A(n, n), Bp(n, 2), Cq(2, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = g(rng);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 2; ++j) {
        Bp(i, j) = g(rng);
        Cq(j, i) = g(rng);
      }
    A -= (SpectralAbscissa(A) + 0.5) * Eigen::MatrixXd::Identity(n, n);
    const ParameterMarginResult r = RealParameterMargin(A, Bp * Cq);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.factor_rank, 2);
    EXPECT_LE(r.small_gain_bound, r.upper_margin * (1 + 1e-9)) << "trial " << trial;
    EXPECT_LE(r.small_gain_bound, r.lower_margin * (1 + 1e-9)) << "trial " << trial;
    if (std::isfinite(r.upper_margin)) {
      EXPECT_LT(r.upper_inside_abscissa, 0.0) << "trial " << trial;
      EXPECT_GE(r.upper_outside_abscissa, 0.0) << "trial " << trial;
    }
    if (std::isfinite(r.lower_margin)) {
      EXPECT_LT(r.lower_inside_abscissa, 0.0) << "trial " << trial;
      EXPECT_GE(r.lower_outside_abscissa, 0.0) << "trial " << trial;
    }
  }
}

TEST(RealParameterMargin, BadInputIsRefused) {
  EXPECT_THROW(RealParameterMargin(Oscillator(-0.1), Eigen::MatrixXd::Identity(2, 2)), InputError);
  EXPECT_THROW(RealParameterMargin(Oscillator(0.1), Eigen::MatrixXd::Zero(2, 2)), InputError);
  EXPECT_THROW(RealParameterMargin(Oscillator(0.1), Eigen::MatrixXd::Identity(3, 3)), InputError);
}

}  // namespace
}  // namespace design::hinf
