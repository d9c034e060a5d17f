// H∞ norm (AB13DD and the Eigen Hamiltonian bisection) and transmission zeros (AB08ND), each
// against closed forms:
//  - k/(s + a): ‖G‖∞ = k/a at ω = 0;
//  - ωn²/(s² + 2ζωn s + ωn²), ζ < 1/√2: peak 1/(2ζ√(1 − ζ²)) at ω = ωn√(1 − 2ζ²);
//  - a MIMO block-diagonal system: the larger of the two SISO peaks;
//  - random stable systems: the two methods against each other, and against a dense
//    frequency sweep (a lower bound that must come within the sweep's resolution);
//  - zeros of SISO and MIMO systems built from known numerator roots; an unstable system has
//    no H∞ norm (reported, not computed).

#include "design/hinf/norm.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "design/core/error.h"
#include "design/hinf/zeros.h"

namespace design::hinf {
namespace {

constexpr double kNormTolerance = 1e-8;  // relative, both methods
constexpr double kZeroTolerance = 1e-9;  // relative to max(1, |z|)

StateSpace FirstOrder(double k, double a) {
  return {Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, 1.0),
          Eigen::MatrixXd::Constant(1, 1, k), Eigen::MatrixXd::Zero(1, 1)};
}

StateSpace SecondOrder(double wn, double zeta) {
  StateSpace s;
  s.A = (Eigen::MatrixXd(2, 2) << 0, 1, -wn * wn, -2 * zeta * wn).finished();
  s.B = (Eigen::MatrixXd(2, 1) << 0, wn * wn).finished();
  s.C = (Eigen::MatrixXd(1, 2) << 1, 0).finished();
  s.D = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

StateSpace RandomStable(int n, int m, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd x(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) x(i, j) = g(rng);
    return x;
  };
  StateSpace s{rnd(n, n), rnd(n, m), rnd(p, n), rnd(p, m)};
  const double shift = SpectralAbscissa(s.A);
  s.A -= (shift + 0.2) * Eigen::MatrixXd::Identity(n, n);
  return s;
}

TEST(HinfNorm, FirstOrderLagPeaksAtDcWithGainOverPole) {
  const StateSpace g = FirstOrder(3.0, 0.5);
  for (const auto& r : {HinfNorm(g), HinfNormByHamiltonianBisection(g)}) {
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.norm, 6.0, kNormTolerance * 6.0);
    EXPECT_NEAR(r.peak_frequency_rad_s, 0.0, 1e-6);
  }
}

TEST(HinfNorm, SecondOrderResonancePeakMatchesTheClosedForm) {
  for (const double zeta : {0.02, 0.1, 0.3, 0.6}) {
    const double wn = 40.0;
    const StateSpace g = SecondOrder(wn, zeta);
    const double peak = 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta));
    const double w_peak = wn * std::sqrt(1 - 2 * zeta * zeta);
    const HinfNormResult a = HinfNorm(g), b = HinfNormByHamiltonianBisection(g);
    ASSERT_TRUE(a.ok()) << a.message;
    ASSERT_TRUE(b.ok()) << b.message;
    EXPECT_NEAR(a.norm, peak, kNormTolerance * peak) << "zeta " << zeta;
    EXPECT_NEAR(b.norm, peak, kNormTolerance * peak) << "zeta " << zeta;
    EXPECT_LE(b.norm, b.upper_bound);
    // The peak is flat: its frequency is known to about sqrt(tolerance).
    EXPECT_NEAR(a.peak_frequency_rad_s, w_peak, 1e-3 * wn) << "zeta " << zeta;
    EXPECT_NEAR(b.peak_frequency_rad_s, w_peak, 1e-3 * wn) << "zeta " << zeta;
  }
}

TEST(HinfNorm, BlockDiagonalMimoSystemIsTheLargerPeak) {
  const StateSpace g1 = SecondOrder(10.0, 0.05), g2 = FirstOrder(2.0, 0.1);
  StateSpace g;
  g.A = Eigen::MatrixXd::Zero(3, 3);
  g.A.topLeftCorner(2, 2) = g1.A;
  g.A(2, 2) = g2.A(0, 0);
  g.B = Eigen::MatrixXd::Zero(3, 2);
  g.B.topLeftCorner(2, 1) = g1.B;
  g.B(2, 1) = 1.0;
  g.C = Eigen::MatrixXd::Zero(2, 3);
  g.C.topLeftCorner(1, 2) = g1.C;
  g.C(1, 2) = 2.0;
  g.D = Eigen::MatrixXd::Zero(2, 2);
  const double expected = std::max(1.0 / (2 * 0.05 * std::sqrt(1 - 0.0025)), 20.0);
  EXPECT_NEAR(HinfNorm(g).norm, expected, kNormTolerance * expected);
  EXPECT_NEAR(HinfNormByHamiltonianBisection(g).norm, expected, kNormTolerance * expected);
}

TEST(HinfNorm, SlicotAndHamiltonianBisectionAgreeOnRandomSystems) {
  double worst = 0.0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const StateSpace g = RandomStable(8 + static_cast<int>(seed % 5), 3, 2, seed);
    const HinfNormResult a = HinfNorm(g), b = HinfNormByHamiltonianBisection(g);
    ASSERT_TRUE(a.ok()) << a.message;
    ASSERT_TRUE(b.ok()) << b.message;
    worst = std::max(worst, std::abs(a.norm - b.norm) / a.norm);
    // A sweep is a lower bound; it must not exceed either result.
    double sweep = 0.0;
    for (int k = 0; k <= 2000; ++k) {
      const double w = 1e-3 * std::pow(1e7, k / 2000.0);
      sweep = std::max(
          sweep, Eigen::JacobiSVD<Eigen::MatrixXcd>(FrequencyResponse(g, w)).singularValues()(0));
    }
    EXPECT_LE(sweep, a.norm * (1 + 1e-9)) << "seed " << seed;
    EXPECT_GE(sweep, a.norm * (1 - 1e-2)) << "seed " << seed;
  }
  EXPECT_LT(worst, 1e-8) << "worst relative difference AB13DD vs bisection";
  RecordProperty("worst_relative_difference", std::to_string(worst));
  std::printf("worst relative difference AB13DD vs bisection: %.2e\n", worst);
}

TEST(HinfNorm, UnstableSystemIsReportedNotComputed) {
  const StateSpace g = FirstOrder(1.0, -0.5);
  EXPECT_EQ(HinfNorm(g).status, NormStatus::kUnstable);
  EXPECT_EQ(HinfNormByHamiltonianBisection(g).status, NormStatus::kUnstable);
  StateSpace bad = g;
  bad.D = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_THROW(HinfNorm(bad), InputError);
  HinfNormOptions o;
  o.relative_tolerance = 0;
  EXPECT_THROW(HinfNorm(g, o), InputError);
}

void ExpectZeros(std::vector<std::complex<double>> got, std::vector<std::complex<double>> want) {
  auto by_re_im = [](const std::complex<double>& x, const std::complex<double>& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  };
  std::sort(want.begin(), want.end(), by_re_im);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_LT(std::abs(got[i] - want[i]), kZeroTolerance * std::max(1.0, std::abs(want[i])))
        << "zero " << i << ": " << got[i] << " vs " << want[i];
  }
}

// Controllable canonical form of num(s)/den(s), den monic of degree n, num of degree < n.
StateSpace Canonical(const std::vector<double>& num, const std::vector<double>& den) {
  const int n = static_cast<int>(den.size()) - 1;  // den = [1, a1, ..., an]
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) s.A(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) s.A(n - 1, j) = -den[static_cast<std::size_t>(n - j)];
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.B(n - 1, 0) = 1.0;
  s.C = Eigen::MatrixXd::Zero(1, n);  // num = [b_{n-1}, ..., b0] (highest first)
  const int k = static_cast<int>(num.size());
  for (int j = 0; j < k; ++j) s.C(0, k - 1 - j) = num[static_cast<std::size_t>(j)];
  s.D = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

TEST(TransmissionZeros, SisoZerosAreTheNumeratorRoots) {
  // (s + 2)(s − 3) / ((s + 1)(s + 4)(s + 5)): num s² − s − 6, den s³ + 10s² + 29s + 20.
  const ZerosResult r = TransmissionZeros(Canonical({1, -1, -6}, {1, 10, 29, 20}));
  ASSERT_TRUE(r.ok) << r.message;
  ExpectZeros(r.zeros, {{-2, 0}, {3, 0}});
  EXPECT_EQ(r.normal_rank, 1);
  // Complex pair: s² + 2s + 5 → −1 ± 2j, over a 4th-order denominator.
  const ZerosResult c = TransmissionZeros(Canonical({1, 2, 5}, {1, 6, 13, 12, 4}));
  ASSERT_TRUE(c.ok) << c.message;
  ExpectZeros(c.zeros, {{-1, 2}, {-1, -2}});
}

TEST(TransmissionZeros, BlockDiagonalMimoZerosAreTheUnion) {
  // diag((s + 2)/(s + 1)², (s − 1)/(s + 3)): zeros −2 and 1.
  const StateSpace g1 = Canonical({1, 2}, {1, 2, 1}), g2 = Canonical({-4}, {1, 3});  // + D = 1
  StateSpace g;
  g.A = Eigen::MatrixXd::Zero(3, 3);
  g.A.topLeftCorner(2, 2) = g1.A;
  g.A(2, 2) = g2.A(0, 0);
  g.B = Eigen::MatrixXd::Zero(3, 2);
  g.B.topLeftCorner(2, 1) = g1.B;
  g.B(2, 1) = 1.0;
  g.C = Eigen::MatrixXd::Zero(2, 3);
  g.C.topLeftCorner(1, 2) = g1.C;
  g.C(1, 2) = g2.C(0, 0);
  g.D = Eigen::MatrixXd::Zero(2, 2);
  g.D(1, 1) = 1.0;  // (s − 1)/(s + 3) = 1 − 4/(s + 3)
  const ZerosResult r = TransmissionZeros(g);
  ASSERT_TRUE(r.ok) << r.message;
  ExpectZeros(r.zeros, {{-2, 0}, {1, 0}});
  EXPECT_EQ(r.normal_rank, 2);
}

}  // namespace
}  // namespace design::hinf
