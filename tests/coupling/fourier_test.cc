// Real DFT and periodic matrix series against trigonometric polynomials with known coefficients.
#include "design/coupling/fourier.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/core/units.h"

namespace design::coupling {
namespace {

constexpr double kPi = units::kPi;
constexpr double kTol = 1e-13;  // DFT of exactly representable data: round-off only

// x(θ) = 0.5 + 2 cos 2θ − 0.3 sin 2θ + 0.1 cos 6θ + 0.7 sin 8θ, harmonics 0, 1, 3, 4.
double Signal(double t) {
  return 0.5 + 2.0 * std::cos(2 * t) - 0.3 * std::sin(2 * t) + 0.1 * std::cos(6 * t) +
         0.7 * std::sin(8 * t);
}

TEST(CouplingRealDft, RecoversTrigonometricPolynomialCoefficients) {
  const int m = 16;
  Eigen::MatrixXd x(1, m);
  for (int j = 0; j < m; ++j) x(0, j) = Signal(kPi * j / m);
  Eigen::MatrixXd a, b;
  RealDft(x, m / 2, &a, &b);
  Eigen::VectorXd a_ref = Eigen::VectorXd::Zero(m / 2 + 1), b_ref = a_ref;
  a_ref[0] = 0.5;
  a_ref[1] = 2.0;
  b_ref[1] = -0.3;
  a_ref[3] = 0.1;
  b_ref[4] = 0.7;
  EXPECT_LT((a.row(0).transpose() - a_ref).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((b.row(0).transpose() - b_ref).cwiseAbs().maxCoeff(), kTol);
  // Round trip.
  const Eigen::MatrixXd back = InverseRealDft(a, b, m);
  EXPECT_LT((back - x).cwiseAbs().maxCoeff(), kTol);
}

TEST(CouplingRealDft, NyquistTermIsACosineWithUnitWeight) {
  const int m = 8;
  Eigen::MatrixXd x(1, m);
  for (int j = 0; j < m; ++j) x(0, j) = 0.25 * std::cos(2.0 * (m / 2) * kPi * j / m);
  Eigen::MatrixXd a, b;
  RealDft(x, m / 2, &a, &b);
  EXPECT_NEAR(a(0, m / 2), 0.25, kTol);
  EXPECT_NEAR(b(0, m / 2), 0.0, kTol);
  EXPECT_LT(a.leftCols(m / 2).cwiseAbs().maxCoeff(), kTol);
}

TEST(CouplingDifferentiateSpectrum, MatchesAnalyticDerivative) {
  const int m = 32;
  Eigen::MatrixXd x(1, m);
  for (int j = 0; j < m; ++j) x(0, j) = Signal(kPi * j / m);
  Eigen::MatrixXd a, b;
  RealDft(x, 5, &a, &b);
  DifferentiateSpectrum(2, &a, &b);
  const Eigen::MatrixXd d2 = InverseRealDft(a, b, m);
  double worst = 0.0;
  for (int j = 0; j < m; ++j) {
    const double t = kPi * j / m;
    const double ref = -8.0 * std::cos(2 * t) + 1.2 * std::sin(2 * t) - 3.6 * std::cos(6 * t) -
                       44.8 * std::sin(8 * t);
    worst = std::max(worst, std::abs(d2(0, j) - ref));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(CouplingPeriodicMatrix, EvaluateDerivativeCongruenceAndTrim) {
  PeriodicMatrix p(2, 1, 3);
  p.mutable_cos(0) << 1.0, 2.0;
  p.mutable_cos(1) << 0.5, 0.0;
  p.mutable_sin(2) << 0.0, -1.5;
  p.mutable_sin(3) << 1e-20, 0.0;
  const double t = 0.37;
  Eigen::Vector2d ref(1.0 + 0.5 * std::cos(2 * t), 2.0 - 1.5 * std::sin(4 * t));
  EXPECT_LT((p.Evaluate(t) - ref).cwiseAbs().maxCoeff(), kTol);
  Eigen::Vector2d dref(-1.0 * std::sin(2 * t), -6.0 * std::cos(4 * t));
  EXPECT_LT((p.EvaluateDerivative(t, 1) - dref).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::MatrixXd l(2, 3);
  l << 1, 2, 3, 4, 5, 6;
  const Eigen::MatrixXd r = Eigen::MatrixXd::Constant(1, 1, 2.0);
  EXPECT_LT((p.Congruence(l, r).Evaluate(t) - l.transpose() * ref * 2.0).cwiseAbs().maxCoeff(),
            1e-12);
  p.Trim(1e-12);
  EXPECT_EQ(p.num_harmonics(), 2);
}

}  // namespace
}  // namespace design::coupling
