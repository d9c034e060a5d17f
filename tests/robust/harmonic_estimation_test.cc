// The MHAVC's signal processing against closed forms:
//  - the moving-average estimator (Eq. 7.8) recovers the coefficients of a trigonometric
//    polynomial exactly over whole revolutions sampled evenly;
//  - with seeded white noise the spread of the estimates over many windows is the Eq. 7.14
//    value Δ = √(2 T_s / T_conv) / SNR (Fig. 7.17), for several windows and SNRs;
//  - batch least squares (Eq. 7.16) recovers a known T and offset from random experiments, and
//    refuses experiments that do not span the inputs.
// (The identification through the simulated loop is in avc_simulation_test.cc.)

#include "design/robust/harmonic_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "design/core/error.h"

namespace design::robust {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(HarmonicEstimation, RecoversATrigonometricPolynomialOverWholeRevolutions) {
  const int nc = 2, nh = 3;
  Eigen::VectorXd truth = Eigen::VectorXd::Random((2 * nh + 1) * nc);
  const int per_rev = 40, revs = 7;
  const double omega = 2 * kPi * 25.0, ts = 2 * kPi / omega / per_rev;
  HarmonicCoefficientEstimator est(nc, nh);
  for (int k = 0; k < per_rev * revs; ++k) {
    const double th = omega * k * ts;
    Eigen::VectorXd y = truth.head(nc);
    for (int m = 1; m <= nh; ++m)
      y += std::sin(m * th) * truth.segment((2 * m - 1) * nc, nc) +
           std::cos(m * th) * truth.segment(2 * m * nc, nc);
    est.Add(y, th, omega * ts);
  }
  const double err = (est.Estimate() - truth).cwiseAbs().maxCoeff();
  std::cout << "[ achieved ] max |Y_hat - Y| = " << err << "\n";
  EXPECT_LT(err, 1e-13);
  EXPECT_EQ(est.samples(), per_rev * revs);
}

TEST(HarmonicEstimation, NoiseSpreadIsEquation714) {
  const double fs = 1000.0, ts = 1 / fs;
  const double omega = 4815 * 2 * kPi / 60;
  const double amplitude = 1e-5;  // y = a sin Ωt
  std::mt19937_64 engine(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double snr : {5.0, 25.0}) {
    for (double window : {0.1, 0.5}) {
      const double sigma = amplitude / snr;
      const long n = std::lround(window * fs);
      const int trials = 1500;
      double sum2 = 0.0;
      for (int t = 0; t < trials; ++t) {
        // The estimator is linear: its error from the noise is its estimate of the noise
        // alone, next to the deterministic leakage of a window that is not whole revolutions
        // (which Eq. 7.14 does not describe).
        HarmonicCoefficientEstimator clean(1, 1), noisy(1, 1);
        const double t0 = t * 0.37;  // windows start anywhere
        for (long k = 0; k < n; ++k) {
          const double th = omega * (t0 + k * ts);
          Eigen::VectorXd y(1);
          y(0) = amplitude * std::sin(th);
          clean.Add(y, th, omega * ts);
          y(0) += sigma * normal(engine);
          noisy.Add(y, th, omega * ts);
        }
        const double e = noisy.Estimate()(1) - clean.Estimate()(1);  // the sine coefficient
        sum2 += e * e;
      }
      const double measured = std::sqrt(sum2 / trials) / amplitude;
      const double predicted = RelativeCoefficientError(snr, window, ts);
      std::cout << "[ achieved ] SNR " << snr << ", T_conv " << window << " s: Delta measured "
                << measured << ", Eq. 7.14 " << predicted << "\n";
      // The spread of an RMS over 1500 trials is ~1/sqrt(3000) = 1.8%.
      EXPECT_NEAR(measured, predicted, 0.06 * predicted);
    }
  }
}

TEST(HarmonicEstimation, BatchLeastSquaresRecoversAKnownTransferMatrix) {
  std::mt19937_64 engine(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int ny = 12, nu = 10, p = 200;
  Eigen::MatrixXd t(ny, nu);
  for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = 1e-5 * normal(engine);
  Eigen::VectorXd offset(ny);
  for (int k = 0; k < ny; ++k) offset(k) = 3e-6 * normal(engine);
  Eigen::MatrixXd u(nu, p), y(ny, p);
  const double noise = 1e-9;
  for (int i = 0; i < p; ++i) {
    for (int k = 0; k < nu; ++k) u(k, i) = normal(engine);
    y.col(i) = t * u.col(i) + offset;
    for (int k = 0; k < ny; ++k) y(k, i) += noise * normal(engine);
  }
  Eigen::VectorXd off;
  const Eigen::MatrixXd th = IdentifyTransferMatrixWithOffset(u, y, &off);
  const double err = (th - t).cwiseAbs().maxCoeff() / t.cwiseAbs().maxCoeff();
  std::cout << "[ achieved ] max |T_hat - T| / max = " << err << ", offset error "
            << (off - offset).cwiseAbs().maxCoeff() << " m\n";
  // Noise 1e-9 on unit inputs over 200 experiments: entry errors ~1e-9/sqrt(200) ~ 1e-10.
  EXPECT_LT(err, 1e-4);
  EXPECT_LT((off - offset).cwiseAbs().maxCoeff(), 1e-9);
  // Without noise it is exact.
  const Eigen::MatrixXd exact = IdentifyTransferMatrix(u, t * u);
  EXPECT_LT((exact - t).cwiseAbs().maxCoeff(), 1e-12 * t.cwiseAbs().maxCoeff());
  // Fewer experiments than inputs do not determine T.
  EXPECT_THROW(IdentifyTransferMatrix(u.leftCols(nu - 1), y.leftCols(nu - 1)), InputError);
}

}  // namespace
}  // namespace design::robust
