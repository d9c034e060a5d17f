// Matrix exponential and phi-functions against closed forms, Eigen's independent
// MatrixFunctions implementation, and the augmented-matrix identity for phi-functions.
#include "design/floquet/expm.h"

#include <gtest/gtest.h>

#include <random>
#include <unsupported/Eigen/MatrixFunctions>

namespace design::floquet {
namespace {

// Worst relative entry error, reported by the tests.
double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(Expm, RotationClosedForm) {
  // exp([0 w; -w 0] t) = [cos sin; -sin cos]: exercises every Pade degree via the scale.
  constexpr double kTol = 1e-14;
  for (double wt : {1e-3, 0.2, 0.9, 2.0, 5.0, 40.0}) {
    Eigen::MatrixXd a(2, 2);
    a << 0, wt, -wt, 0;
    Eigen::MatrixXd expected(2, 2);
    expected << std::cos(wt), std::sin(wt), -std::sin(wt), std::cos(wt);
    ExpmWorkspace ws(2);
    Eigen::MatrixXd out(2, 2);
    Expm(a, &ws, out);
    EXPECT_LT(RelativeError(out, expected), kTol * std::max(1.0, wt)) << "wt = " << wt;
  }
}

TEST(Expm, AgreesWithExtendedPrecisionOnStiffSecondOrderMatrix) {
  // [0 I; -K -C] with omega up to ~3000 rad/s and a -1e4 pole, times a step of 1 ms.
  constexpr double kTol = 1e-11;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int m = 12;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m, m), c = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < m; ++i) {
    k(i, i) = 1e4 * (1 + 900 * (u(rng) + 1));
    c(i, i) = 1.0;
  }
  c(3, 3) = 1e4;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  a.topRightCorner(m, m).setIdentity();
  a.bottomLeftCorner(m, m) = -k;
  a.bottomRightCorner(m, m) = -c;
  for (int j = 0; j < 2 * m; ++j) a(2 * m - 1, j) += 10 * u(rng);
  for (double h : {1e-5, 1e-4, 1e-3}) {
    const Eigen::MatrixXd z = a * h;
    ExpmWorkspace ws(2 * m);
    Eigen::MatrixXd out(2 * m, 2 * m);
    const ExpmInfo info = Expm(z, &ws, out);
    // Reference in extended precision (80-bit long double), Eigen's own algorithm.
    using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    const MatrixXld zl = z.cast<long double>();
    const Eigen::MatrixXd reference = MatrixXld(zl.exp()).cast<double>();
    EXPECT_LT(RelativeError(out, reference), kTol)
        << "h = " << h << " pade " << info.pade_degree << " s " << info.squarings;
  }
}

TEST(Expm, InverseIdentity) {
  // exp(A) exp(-A) = I up to rounding amplified by ||exp(A)|| ||exp(-A)||.
  constexpr double kTol = 1e-13;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Eigen::MatrixXd a(30, 30);
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 30; ++i) a(i, j) = g(rng);
  ExpmWorkspace ws(30);
  Eigen::MatrixXd e(30, 30), einv(30, 30);
  Expm(a, &ws, e);
  Expm(-a, &ws, einv);
  const Eigen::MatrixXd prod = e * einv;
  const double amplification =
      e.cwiseAbs().rowwise().sum().maxCoeff() * einv.cwiseAbs().rowwise().sum().maxCoeff();
  EXPECT_LT((prod - Eigen::MatrixXd::Identity(30, 30)).cwiseAbs().maxCoeff(), kTol * amplification);
}

TEST(PhiFunctions, AgreeWithAugmentedMatrixExponential) {
  // exp([Z I 0 0; 0 0 I 0; 0 0 0 I; 0 0 0 0]) has phi_0..phi_3(Z) in its first block row
  // (Sidje, ACM TOMS 24 (1998), Thm. 1); evaluated with Eigen's MatrixFunctions.
  constexpr double kTol = 1e-11;
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  const int n = 8;
  for (double scale : {1e-3, 0.3, 4.0, 30.0}) {
    Eigen::MatrixXd z(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) z(i, j) = g(rng);
    z -= 2.0 * Eigen::MatrixXd::Identity(n, n);
    z *= scale;
    Eigen::MatrixXd big = Eigen::MatrixXd::Zero(4 * n, 4 * n);
    big.topLeftCorner(n, n) = z;
    for (int k = 0; k < 3; ++k) big.block(k * n, (k + 1) * n, n, n).setIdentity();
    const Eigen::MatrixXd reference = big.exp();
    const PhiFunctions phi = ComputePhiFunctions(z);
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT(RelativeError(phi.phi[k], reference.block(0, k * n, n, n)), kTol)
          << "phi_" << k << " scale " << scale;
    }
  }
}

}  // namespace
}  // namespace design::floquet
