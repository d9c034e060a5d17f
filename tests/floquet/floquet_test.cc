// Floquet analysis against independent references: published Mathieu characteristic values,
// the damped-to-undamped Mathieu map, closed-form monodromies, the tight DOPRI reference, and a
// long time-domain simulation written here.
#include "design/floquet/floquet.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "design/core/error.h"
#include "floquet/driveline_like_system.h"
#include "floquet/reference_check.h"

namespace design::floquet {
namespace {

// x'' + c x' + (a - 2 q cos 2t) x = 0 as x' = A(t) x, T = pi, w = 2 (order 1 = cos 2t).
PeriodicSystem Mathieu(double a, double q, double c = 0.0) {
  PeriodicSystem s;
  s.period_s = M_PI;
  s.A.mean = (Eigen::MatrixXd(2, 2) << 0, 1, -a, -c).finished();
  s.A.harmonics.push_back(
      {1, Eigen::MatrixXd(), (Eigen::MatrixXd(2, 2) << 0, 0, 2 * q, 0).finished()});
  return s;
}

// Characteristic values from the Hill matrices of the Fourier recurrences (McLachlan, Theory
// and Application of Mathieu Functions, 1947, Sec. 3.1): an independent check that the table
// values quoted below are the published ones. kind: 0 a_even, 1 b_even, 2 a_odd, 3 b_odd.
double HillCharacteristicValue(int kind, int index, double q) {
  const int size = 40;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(size, size);
  for (int k = 0; k < size; ++k) {
    double order = 0;
    if (kind == 0) order = 2 * k;
    if (kind == 1) order = 2 * (k + 1);
    if (kind >= 2) order = 2 * k + 1;
    m(k, k) = order * order;
    if (k + 1 < size) m(k, k + 1) = m(k + 1, k) = q;
  }
  if (kind == 0) m(0, 1) = m(1, 0) = std::sqrt(2.0) * q;  // symmetrised A0 row
  if (kind == 2) m(0, 0) += q;
  if (kind == 3) m(0, 0) -= q;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
  return es.eigenvalues()(index);
}

struct Transition {
  const char* name;
  int kind, index;
  double q, a;
  double trace;  // tr Phi(pi) on the transition curve: +2 (period pi) or -2 (period 2 pi)
};
// Abramowitz & Stegun, Handbook of Mathematical Functions (1964), Table 20.1.
const Transition kTransitions[] = {
    {"a0(1)", 0, 0, 1.0, -0.45513860, 2.0},  {"b1(1)", 3, 0, 1.0, -0.11024882, -2.0},
    {"a1(1)", 2, 0, 1.0, 1.85910807, -2.0},  {"b2(1)", 1, 0, 1.0, 3.91702477, 2.0},
    {"a2(1)", 0, 1, 1.0, 4.37130098, 2.0},   {"a0(5)", 0, 0, 5.0, -5.80004602, 2.0},
    {"b1(5)", 3, 0, 5.0, -5.79008060, -2.0}, {"a1(5)", 2, 0, 5.0, 1.85818754, -2.0},
    {"b2(5)", 1, 0, 5.0, 2.09946045, 2.0},   {"a2(5)", 0, 1, 5.0, 7.44910974, 2.0},
};

TEST(Mathieu, QuotedTableValuesMatchHillMatrices) {
  constexpr double kTableRounding = 6e-9;  // 8 decimals
  for (const Transition& t : kTransitions) {
    EXPECT_NEAR(HillCharacteristicValue(t.kind, t.index, t.q), t.a, kTableRounding) << t.name;
  }
}

TEST(Mathieu, TransitionCurvesHaveMultipliersAtPlusMinusOne) {
  // On a transition curve tr Phi = +-2 (det Phi = 1). The table rounds a to 5e-9 and
  // |d tr / d a| reaches ~70 at q = 5, so the Floquet check uses the characteristic value of the
  // 40-term Hill matrix (converged to ~1e-14, and equal to the table within its rounding by the
  // test above) and a trace tolerance of 1e-8.
  constexpr double kTraceTol = 1e-8;
  for (Method method : {Method::kExponentialRK4, Method::kLawson4, Method::kRungeKutta4,
                        Method::kDormandPrince54, Method::kMagnus4}) {
    double worst = 0;
    for (const Transition& t : kTransitions) {
      FloquetOptions o;
      o.method = method;
      o.multiplier_tolerance = 1e-10;
      const double a = HillCharacteristicValue(t.kind, t.index, t.q);
      const FloquetResult r = AnalyzeFloquet(Mathieu(a, t.q), o);
      ASSERT_EQ(r.status, FloquetStatus::kConverged) << t.name << " " << r.message;
      const double err = std::abs(r.monodromy.trace() - t.trace);
      worst = std::max(worst, err);
      EXPECT_LT(err, kTraceTol) << t.name << " " << MethodName(method);
      EXPECT_NEAR(r.monodromy.determinant(), 1.0, 1e-9) << t.name;  // Liouville: tr A = 0
      // Both multipliers at +-1 to the square root of the trace tolerance (Jordan block).
      for (const auto& m : r.multipliers)
        EXPECT_LT(std::abs(m.multiplier - t.trace / 2), 1e-4) << t.name;
    }
    std::printf("[ worst ] %s |tr Phi -+ 2| = %.2e\n", MethodName(method), worst);
  }
}

TEST(Mathieu, DampingShiftsExponentsByMinusHalfC) {
  // x = exp(-c t / 2) y maps x'' + c x' + (a - 2q cos 2t) x = 0 onto
  // y'' + (a - c^2/4 - 2q cos 2t) y = 0. On the transition a - c^2/4 = a0(1) both damped
  // exponents are -c/2: tr Phi = 2 exp(-c pi / 2).
  constexpr double kTol = 1e-7;
  const double c = 0.3, a0 = -0.45513860;
  const FloquetResult r = AnalyzeFloquet(Mathieu(a0 + c * c / 4, 1.0, c));
  EXPECT_NEAR(r.monodromy.trace(), 2 * std::exp(-c * M_PI / 2), kTol);
  // Inside the first instability tongue (a = 1, q = 1) the real parts are -c/2 +- sigma where
  // sigma comes from the undamped system; checked against a second, undamped analysis.
  const FloquetResult damped = AnalyzeFloquet(Mathieu(1.0 + c * c / 4, 1.0, c));
  const FloquetResult undamped = AnalyzeFloquet(Mathieu(1.0, 1.0));
  ASSERT_EQ(damped.multipliers.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(damped.multipliers[i].exponent_per_s.real(),
                undamped.multipliers[i].exponent_per_s.real() - c / 2, 1e-9);
  }
  EXPECT_EQ(undamped.verdict, Verdict::kUnstable);
  EXPECT_GT(undamped.max_real_exponent_per_s, 0.1);
}

// Rotating frame: x = R(t) z with z' = B z and R(t) = exp(w t J), J = blockdiag([0 -1; 1 0]),
// gives x' = (w J + R B R^T) x with harmonics cos 2wt, sin 2wt, and Phi(T) = exp(B T) exactly.
PeriodicSystem RotatingFrame(const Eigen::MatrixXd& b, double period) {
  const int n = static_cast<int>(b.rows());
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; i += 2) {
    j(i, i + 1) = -1;
    j(i + 1, i) = 1;
  }
  const double w = 2 * M_PI / period;
  PeriodicSystem s;
  s.period_s = period;
  s.A.mean = w * j + 0.5 * (b - j * b * j);
  s.A.harmonics.push_back({2, 0.5 * (j * b - b * j), 0.5 * (b + j * b * j)});
  return s;
}

// a(nu, q) such that x'' + (a - 2q cos 2t) x = 0 has the characteristic exponent nu (solutions
// e^{i nu t} sum_k c_k e^{2ikt}, McLachlan Sec. 4.1): the smallest eigenvalue of the symmetric
// tridiagonal Hill matrix diag((nu + 2k)^2) + q (sub- and super-diagonal), k = -K..K. With nu
// real in (0, 1) the point lies inside the first stability band and the multipliers over T = pi
// are exactly e^{+-i pi nu}.
double HillValueForExponent(double nu, double q) {
  const int k_max = 30, size = 2 * k_max + 1;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(size, size);
  for (int i = 0; i < size; ++i) {
    const double order = nu + 2.0 * (i - k_max);
    m(i, i) = order * order;
    if (i + 1 < size) m(i, i + 1) = m(i + 1, i) = q;
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues()(0);
}

TEST(Magnus, LargeSlowPeriodicPartMatchesHillExponentWithFewerSteps) {
  // q = 10: ||P|| T = 2 q pi = 63, so ETDRK4 (P explicit, h ||P|| <= 1) needs many steps; the
  // Gauss-Magnus step exponentiates P with L. Both must reach the exact multipliers
  // e^{+-i pi nu}, Magnus in fewer steps (measured: 1024 against 2048 at 1e-10; the large gains
  // are on the stiff driveline loops, tests/robust and docs/performance.md round 4).
  constexpr double kTol = 1e-8;
  const double q = 10.0, nu = 0.4;
  const double a = HillValueForExponent(nu, q);
  const std::complex<double> exact = std::exp(std::complex<double>(0.0, M_PI * nu));
  int steps[2] = {0, 0};
  int k = 0;
  for (Method method : {Method::kExponentialRK4, Method::kMagnus4}) {
    FloquetOptions o;
    o.method = method;
    o.multiplier_tolerance = 1e-10;
    const FloquetResult r = AnalyzeFloquet(Mathieu(a, q), o);
    ASSERT_EQ(r.status, FloquetStatus::kConverged) << MethodName(method) << " " << r.message;
    double err = 0;
    for (const auto& m : r.multipliers)
      err = std::max(
          err, std::min(std::abs(m.multiplier - exact), std::abs(m.multiplier - std::conj(exact))));
    EXPECT_LT(err, kTol) << MethodName(method);
    steps[k++] = r.steps;
    std::printf("[ worst ] Mathieu q = %g, nu = %g: %s %d steps, |mu - e^{i pi nu}| = %.2e\n", q,
                nu, MethodName(method), r.steps, err);
  }
  EXPECT_LT(steps[1], steps[0]);
}

TEST(ClosedForm, RotatingFrameMonodromyIsExpBT) {
  constexpr double kTol = 1e-9;
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const int n = 8;
  Eigen::MatrixXd b(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) b(i, j) = 20 * g(rng);
  b(0, 0) = -1e4;  // a stiff AMB-like pole
  const double period = 0.03;
  using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::MatrixXd expected =
      MatrixXld((b * period).cast<long double>().eval().exp()).cast<double>();
  for (Method method :
       {Method::kExponentialRK4, Method::kLawson4, Method::kDormandPrince54, Method::kMagnus4}) {
    FloquetOptions o;
    o.method = method;
    o.multiplier_tolerance = 1e-11;
    const FloquetResult r = AnalyzeFloquet(RotatingFrame(b, period), o);
    EXPECT_EQ(r.period_multiplicity, 2);
    const double err =
        (r.monodromy - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff();
    EXPECT_LT(err, kTol) << MethodName(method) << " " << r.message;
    std::printf("[ worst ] rotating frame %s: rel. entry error %.2e (%d steps)\n",
                MethodName(method), err, r.steps);
  }
}

TEST(ClosedForm, CommutingSystemMonodromy) {
  // A(t) = f(t) A0 commutes with itself at all times: Phi(T) = exp(A0 int_0^T f) with
  // f = 1 + 0.6 cos wt + 0.4 sin 2wt, so int f = T.
  constexpr double kTol = 1e-10;
  Eigen::MatrixXd a0(3, 3);
  a0 << -2, 5, 0, -5, -2, 1, 0, 0, -40;
  PeriodicSystem s;
  s.period_s = 0.5;
  s.A.mean = a0;
  s.A.harmonics.push_back({1, Eigen::MatrixXd(), 0.6 * a0});
  s.A.harmonics.push_back({2, 0.4 * a0, Eigen::MatrixXd()});
  const Eigen::MatrixXd expected = (a0 * s.period_s).exp();
  for (Method method :
       {Method::kExponentialRK4, Method::kLawson4, Method::kRungeKutta4, Method::kMagnus4}) {
    FloquetOptions o;
    o.method = method;
    o.multiplier_tolerance = 1e-12;
    const FloquetResult r = AnalyzeFloquet(s, o);
    EXPECT_LT((r.monodromy - expected).cwiseAbs().maxCoeff(), kTol) << MethodName(method);
  }
}

TEST(ClosedForm, ConstantSystemExponentsAreEigenvaluesExactly) {
  Eigen::MatrixXd a0(4, 4);
  a0 << 0, 1, 0, 0, -1e6, -20, 3, 0, 0, 0, 0, 1, 2, 0, -4e4, -1e4;
  PeriodicSystem s;
  s.period_s = 0.3;
  s.A.mean = a0;
  const FloquetResult r = AnalyzeFloquet(s);
  Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(a0).eigenvalues();
  EXPECT_EQ(r.steps, 0);
  for (const auto& m : r.multipliers) {
    double best = 1e300;
    for (int i = 0; i < 4; ++i) best = std::min(best, std::abs(ev(i) - m.exponent_per_s));
    EXPECT_LT(best, 1e-12 * std::abs(m.exponent_per_s));
  }
  // Relative, as above: |A0| ~ 1e6 leaves the -4 1/s eigenvalue ~1e-12 of rounding freedom
  // between two eigen-solves (balanced and not, SSE2 or AVX-512 kernels).
  EXPECT_NEAR(r.max_real_exponent_per_s, ev.real().maxCoeff(),
              1e-12 * std::abs(ev.real().maxCoeff()));
}

TEST(Driveline, EveryMethodAgreesWithTightReferenceAt1000Rpm) {
  testing::CheckAgainstReference(1000.0);
}

TEST(Driveline, LowRankNcvShapedSystemWithAndWithoutExtrapolation) {
  // The NCV-shaped system (periodic terms through 16 coupling coordinates, E(t) varying):
  // ETDRK4 with and without Richardson extrapolation against DOPRI 5(4) at rtol 1e-13. Both
  // must meet the requested 1e-8 and report an estimate no smaller than half the true error.
  constexpr double kRequested = 1e-8, kEstimateHonesty = 2.0;
  const PreparedSystem sys(testing::DrivelineLikeLowRankSystem(46, 1000.0, 16, 0.005));
  FloquetWorkspace ws(sys);
  FloquetOptions ref_o;
  ref_o.method = Method::kDormandPrince54;
  ref_o.dopri.relative_tolerance = 1e-13;
  ref_o.associate_nominal_modes = false;
  const FloquetResult ref = AnalyzeFloquet(sys, ref_o, &ws);
  ASSERT_EQ(ref.status, FloquetStatus::kConverged);
  for (bool extrapolate : {false, true}) {
    FloquetOptions o;
    o.multiplier_tolerance = kRequested;
    o.richardson_extrapolation = extrapolate;
    const FloquetResult r = AnalyzeFloquet(sys, o, &ws);
    ASSERT_EQ(r.status, FloquetStatus::kConverged) << r.message;
    EXPECT_EQ(r.extrapolated, extrapolate);
    const double worst = MaxMultiplierDistance(ref, r, o.watch_radius);
    EXPECT_LT(worst, kRequested) << "extrapolate = " << extrapolate;
    EXPECT_LE(worst, kEstimateHonesty * r.estimated_multiplier_error);
    std::printf(
        "[ worst ] low-rank 1000 rpm, Richardson %-3s %4d steps, |mu - mu_ref| = %.2e "
        "(est. %.1e)\n",
        extrapolate ? "on" : "off", r.steps, worst, r.estimated_multiplier_error);
  }
}

TEST(Driveline, BadlyScaledUnitsGiveTheSameMultipliersAndSteps) {
  // Closed AMB loops in SI units mix metres, velocities and controller states (A s), so
  // ||E^-1 A|| reaches ~1e9. Scaling the states of the driveline-like systems by decades from
  // 1e-9 to 1e9 (not powers of two) must change neither the multipliers, beyond rounding, nor
  // the step count, nor the convergence. Before the balancing of PreparedSystem covered P(t)
  // this case needed 43776 steps and did not converge.
  constexpr double kTol = 1e-11;
  const Eigen::VectorXd d = testing::DecadeScales(46);
  for (int variant = 0; variant < 2; ++variant) {
    const PeriodicSystem original =
        variant == 0 ? testing::DrivelineLikeSystem(46, 1000.0)
                     : testing::DrivelineLikeLowRankSystem(46, 1000.0, 16, 0.005);
    const FloquetResult a = AnalyzeFloquet(original);
    const FloquetResult b = AnalyzeFloquet(testing::DiagonalSimilarity(original, d));
    ASSERT_EQ(a.status, FloquetStatus::kConverged) << a.message;
    ASSERT_EQ(b.status, FloquetStatus::kConverged) << b.message;
    EXPECT_EQ(a.steps, b.steps) << "variant " << variant;
    double worst = 0;
    for (const auto& m : a.multipliers) {
      double best = 1e300;
      for (const auto& k : b.multipliers)
        best = std::min(best, std::abs(k.multiplier - m.multiplier));
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, kTol) << "variant " << variant;
    // The reported monodromy is in the user's (scaled) coordinates: D Phi_b D^-1 = Phi_a.
    const Eigen::MatrixXd back = d.asDiagonal() * b.monodromy * d.cwiseInverse().asDiagonal();
    EXPECT_LT((back - a.monodromy).cwiseAbs().maxCoeff(), kTol * a.monodromy.cwiseAbs().maxCoeff())
        << "variant " << variant;
    std::printf("[ worst ] scaled units variant %d: %d vs %d steps, max |mu - mu_scaled| = %.1e\n",
                variant, a.steps, b.steps, worst);
  }
}

TEST(Driveline, VerdictDecidedEarlyMatchesTheConvergedVerdict) {
  // Far from the boundary (the 46-state system at 1000 RPM, rho = 0.83 or 1.8 for the two
  // periodic parts) the verdict is settled before the multipliers meet 1e-8: fewer monodromies,
  // the same verdict as the converged analysis and the DOPRI reference, and the true error of
  // rho within the reported estimate's safety margin. On a Mathieu transition curve (rho = 1
  // exactly) it is never settled, and the analysis runs to convergence.
  for (const bool low_rank : {false, true}) {
    const PreparedSystem sys(low_rank ? testing::DrivelineLikeLowRankSystem(46, 1000.0)
                                      : testing::DrivelineLikeSystem(46, 1000.0));
    FloquetWorkspace ws(sys);
    FloquetOptions ref_o;
    ref_o.method = Method::kDormandPrince54;
    ref_o.dopri.relative_tolerance = 1e-13;
    const FloquetResult ref = AnalyzeFloquet(sys, ref_o, &ws);
    const FloquetResult full = AnalyzeFloquet(sys, FloquetOptions{}, &ws);
    FloquetOptions o;
    o.decide_verdict_early = true;
    const FloquetResult early = AnalyzeFloquet(sys, o, &ws);
    ASSERT_EQ(early.status, FloquetStatus::kVerdictDecided) << early.message;
    EXPECT_LT(early.monodromies_computed, full.monodromies_computed);
    EXPECT_EQ(early.verdict, full.verdict);
    EXPECT_EQ(early.verdict, ref.verdict);
    const double err = std::abs(early.spectral_radius - ref.spectral_radius);
    EXPECT_LT(err, std::abs(ref.spectral_radius - 1.0) / 2.0);
    std::printf(
        "[ worst ] verdict early (%s): rho %.6f vs ref %.6f, |err| %.1e, %d vs %d monodromies\n",
        low_rank ? "NCV-shaped" : "full", early.spectral_radius, ref.spectral_radius, err,
        early.monodromies_computed, full.monodromies_computed);
  }
  FloquetOptions o;
  o.decide_verdict_early = true;
  o.multiplier_tolerance = 1e-10;
  const double a = HillCharacteristicValue(0, 0, 1.0);  // a0(1): period-pi transition curve
  const FloquetResult r = AnalyzeFloquet(Mathieu(a, 1.0), o);
  EXPECT_EQ(r.status, FloquetStatus::kConverged) << r.message;
}

TEST(Driveline, FactorsAreReusedAcrossPeriodicParts) {
  const PeriodicSystem base = testing::DrivelineLikeSystem(46, 1000.0, 0.02, 1);
  PeriodicSystem other = base;
  for (auto& h : other.A.harmonics) {
    if (h.sine.size()) h.sine *= 1.7;
    if (h.cosine.size()) h.cosine *= 0.5;
  }
  const PreparedSystem s1(base), s2(other);
  FloquetWorkspace ws(s1);
  FloquetOptions o;
  o.fixed_steps = 64;
  const FloquetResult r1 = AnalyzeFloquet(s1, o, &ws);
  EXPECT_FALSE(r1.reused_factors);
  const FloquetResult r2 = AnalyzeFloquet(s2, o, &ws);
  EXPECT_TRUE(r2.reused_factors);
  FloquetWorkspace fresh(s2);
  const FloquetResult r3 = AnalyzeFloquet(s2, o, &fresh);
  EXPECT_EQ((r2.monodromy - r3.monodromy).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Driveline, NominalModeAssociation) {
  // With a small periodic part each Floquet mode is close to one nominal mode: the unwrapped
  // frequency must lie near that mode's imaginary part and e^{s_j T} near the multiplier.
  const PreparedSystem sys(testing::DrivelineLikeSystem(46, 1000.0, 0.0005));
  FloquetWorkspace ws(sys);
  const FloquetResult r = AnalyzeFloquet(sys, FloquetOptions{}, &ws);
  int checked = 0;
  for (const auto& m : r.multipliers) {
    if (std::abs(m.multiplier) < 0.05) continue;
    ASSERT_GE(m.nominal_mode, 0);
    const std::complex<double> s = r.nominal_eigenvalues[m.nominal_mode];
    // First-order perturbation: the nominal multiplier e^{s T} lies near mu, and the unwrapped
    // Floquet frequency near the nominal frequency.
    EXPECT_LT(std::abs(std::exp(s * sys.period_s()) - m.multiplier), 0.02);
    EXPECT_NEAR(m.frequency_rad_s, s.imag(), 0.01 * std::abs(s) + 1.0);
    EXPECT_GT(m.participation, 0.2);
    ++checked;
  }
  EXPECT_GT(checked, 4);
}

TEST(TimeDomain, LongSimulationGrowsAtLargestExponent) {
  // Mathieu a = 1, q = 1 (inside the first tongue) and a damped stable case: integrate one
  // solution over 60 periods with an RK4 written here, h = T/2000, and compare
  // ln(|x(t2)| / |x(t1)|) / (t2 - t1) with max Re lambda.
  for (double c : {0.0, 0.9}) {
    const FloquetResult r = AnalyzeFloquet(Mathieu(1.0 + c * c / 4, 1.0, c));
    auto rhs = [&](double t, const Eigen::Vector2d& x) {
      return Eigen::Vector2d(x(1), -c * x(1) - (1.0 + c * c / 4 - 2 * std::cos(2 * t)) * x(0));
    };
    Eigen::Vector2d x(1.0, 0.3);
    const int per = 2000;
    const double h = M_PI / per;
    double log_norm_at_10 = 0, t = 0;
    double log_scale = 0;  // renormalise to avoid overflow
    for (int p = 0; p < 60; ++p) {
      for (int k = 0; k < per; ++k) {
        const Eigen::Vector2d k1 = rhs(t, x), k2 = rhs(t + h / 2, x + h / 2 * k1),
                              k3 = rhs(t + h / 2, x + h / 2 * k2), k4 = rhs(t + h, x + h * k3);
        x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        t += h;
      }
      log_scale += std::log(x.norm());
      x /= x.norm();
      if (p == 9) log_norm_at_10 = log_scale;
    }
    const double rate = (log_scale - log_norm_at_10) / (50 * M_PI);
    EXPECT_NEAR(rate, r.max_real_exponent_per_s, 1e-3 * std::max(1.0, std::abs(rate)))
        << "c = " << c;
    std::printf("[ worst ] c=%.1f simulated rate %.8f, max Re lambda %.8f\n", c, rate,
                r.max_real_exponent_per_s);
  }
}

TEST(FrozenPhase, WorstCaseOverTheAngle) {
  // A(psi) = diag(-1 + 0.5 cos(psi - 1), -3) has its worst case at psi = 1, max Re = -0.5,
  // written with cos(psi - 1) = cos 1 cos psi + sin 1 sin psi.
  PeriodicSystem s;
  s.period_s = 1.0;
  s.A.mean = (Eigen::MatrixXd(2, 2) << -1, 0, 0, -3).finished();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(2, 2);
  d(0, 0) = 0.5;
  s.A.harmonics.push_back({1, std::sin(1.0) * d, std::cos(1.0) * d});
  const FrozenPhaseResult r = AnalyzeFrozenPhase(PreparedSystem(s));
  EXPECT_NEAR(r.max_real_exponent_per_s, -0.5, 1e-12);
  EXPECT_NEAR(r.worst_phase_rad, 1.0, 1e-5);
  EXPECT_EQ(r.verdict, Verdict::kStable);
}

TEST(Options, MethodNamesRoundTripAndDistanceIgnoresUnwatchedMultipliers) {
  for (const std::string& name : MethodNames()) {
    Method m = Method::kRungeKutta4;
    ASSERT_TRUE(MethodFromName(name, &m)) << name;
    EXPECT_EQ(name, MethodName(m));
  }
  Method m = Method::kAutomatic;
  EXPECT_FALSE(MethodFromName("euler", &m));
  EXPECT_EQ(m, Method::kAutomatic);
  // Reference {1, 0.5i, 0.01}: with radius 0.05 only the first two count; nearest distances 1e-3
  // and 0.
  FloquetResult ref;
  for (std::complex<double> mu : {std::complex<double>(1.0, 0.0), {0.0, 0.5}, {0.01, 0.0}}) {
    FloquetMultiplier entry;
    entry.multiplier = mu;
    ref.multipliers.push_back(entry);
  }
  Eigen::VectorXcd computed(3);
  computed << std::complex<double>(1.001, 0.0), std::complex<double>(0.0, 0.5),
      std::complex<double>(0.3, 0.0);
  EXPECT_NEAR(MaxMultiplierDistance(ref, computed, 0.05), 1e-3, 1e-15);
}

TEST(Options, InvalidFieldsAreNamed) {
  FloquetOptions o;
  o.multiplier_tolerance = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("multiplier_tolerance"), std::string::npos);
  PeriodicSystem s = Mathieu(1, 1);
  s.period_s = 0;
  EXPECT_THROW(PreparedSystem{s}, InputError);
}

// A period so short that ln(mu)/T loses every digit used to give "marginal, error estimate 0
// (converged)" for a stable damped Mathieu system (1e-20 s) and NaN multipliers (1e-320 s).
TEST(PeriodicSystem, APeriodTooShortForTheExponentsIsRefused) {
  for (double period : {1e-20, 1e-320, 0.5 * kMinPeriodS}) {
    SCOPED_TRACE(::testing::Message() << "period_s = " << period);
    PeriodicSystem s = Mathieu(1, 1, 0.2);
    s.period_s = period;
    std::string error;
    EXPECT_FALSE(s.IsValid(&error));
    EXPECT_NE(error.find("period_s"), std::string::npos) << error;
    EXPECT_NE(error.find(">= 1e-12 s"), std::string::npos) << error;
    EXPECT_THROW(PreparedSystem{s}, InputError);
    CallablePeriodicSystem c;
    c.period_s = period;
    c.num_states = 2;
    c.evaluate = [](double, Eigen::Ref<Eigen::MatrixXd>, Eigen::Ref<Eigen::MatrixXd> a) {
      a.setIdentity();
    };
    EXPECT_FALSE(c.IsValid(&error));
    EXPECT_THROW(PreparedSystem{c}, InputError);
  }
  PeriodicSystem s = Mathieu(1, 1, 0.2);
  s.period_s = kMinPeriodS;
  EXPECT_TRUE(s.IsValid(nullptr));
}

// The same E(t), A(t) given as a callable, which always solves the E rows at every evaluation:
// the independent reference for the Fourier-series evaluation of a descriptor system's P(t).
CallablePeriodicSystem AsCallable(const PeriodicSystem& s) {
  CallablePeriodicSystem c;
  c.period_s = s.period_s;
  c.num_states = s.num_states();
  c.mean_E = s.E->mean;
  c.mean_A = s.A.mean;
  c.evaluate = [s](double t, Eigen::Ref<Eigen::MatrixXd> e, Eigen::Ref<Eigen::MatrixXd> a) {
    const double phase = 2.0 * M_PI * t / s.period_s;
    s.E->EvaluateAtPhase(phase, e);
    s.A.EvaluateAtPhase(phase, a);
  };
  return c;
}

// A descriptor system (1 % inertia modulation) is evaluated through the Fourier series of
// E^-1 A - L; with the same fixed steps the multipliers equal the callable's (LU per
// evaluation) to round-off, and the default analyses agree within their tolerance. A strong
// modulation (90 %: harmonics decay by 0.63 per order, too slowly for 256 samples) keeps the
// solve.
TEST(DescriptorSeries, MatchesTheSolvePerEvaluation) {
  for (double modulation : {0.01, 0.9}) {
    SCOPED_TRACE(::testing::Message() << "E modulation " << modulation);
    PeriodicSystem sys = testing::DrivelineLikeSystem(46, 1000.0);
    const int m = 23;
    sys.E->harmonics.front().cosine.bottomRightCorner(m, m) =
        modulation * sys.E->mean.bottomRightCorner(m, m);
    const PreparedSystem fourier(sys), callable(AsCallable(sys));
    EXPECT_EQ(fourier.descriptor_as_series(), modulation < 0.5);
    EXPECT_FALSE(callable.descriptor_as_series());
    if (!fourier.descriptor_as_series()) continue;  // (the Workspace test analyses such a one)
    EXPECT_LT(fourier.descriptor_series_error(), 1e-12);
    FloquetOptions fixed;
    fixed.method = Method::kExponentialRK4;
    fixed.fixed_steps = 208;
    fixed.associate_nominal_modes = false;
    FloquetWorkspace wf(fourier), wc(callable);
    const FloquetResult a = AnalyzeFloquet(fourier, fixed, &wf);
    const FloquetResult b = AnalyzeFloquet(callable, fixed, &wc);
    EXPECT_LT(MaxMultiplierDistance(b, a, 0.05), 1e-11);
    FloquetOptions tight;
    tight.associate_nominal_modes = false;
    const FloquetResult c = AnalyzeFloquet(fourier, tight, &wf);
    const FloquetResult d = AnalyzeFloquet(callable, tight, &wc);
    ASSERT_EQ(c.status, FloquetStatus::kConverged) << c.message;
    ASSERT_EQ(d.status, FloquetStatus::kConverged) << d.message;
    EXPECT_LT(MaxMultiplierDistance(d, c, 0.05), 2e-8);
  }
}

}  // namespace
}  // namespace design::floquet

namespace design::floquet {
namespace {

// A workspace made for an explicit system lacks the descriptor scratch: reusing it on a system
// of the same size with a periodic E must be refused as bad input, not abort (found by the
// Chapter 3 study, whose mass matrix turns periodic with misalignment).
// The E modulation is 95 % so that P(t) = E^-1 A - L has no series that converges by 256
// samples and the descriptor path (LU solve per evaluation, its own scratch) is kept.
TEST(Workspace, ExplicitWorkspaceIsRefusedForAPeriodicDescriptorSystem) {
  const PeriodicSystem explicit_system = Mathieu(1.0, 0.5);
  PeriodicSystem descriptor = explicit_system;
  FourierMatrix e;
  e.mean = Eigen::MatrixXd::Identity(2, 2);
  e.harmonics.push_back(
      {1, Eigen::MatrixXd(), (Eigen::MatrixXd(2, 2) << 0, 0, 0, 0.95).finished()});
  descriptor.E = e;
  const PreparedSystem prepared_explicit(explicit_system);
  const PreparedSystem prepared_descriptor(descriptor);
  ASSERT_FALSE(prepared_descriptor.descriptor_as_series());
  FloquetWorkspace workspace(prepared_explicit);
  EXPECT_TRUE(workspace.Fits(prepared_explicit));
  EXPECT_FALSE(workspace.Fits(prepared_descriptor));
  EXPECT_THROW(AnalyzeFloquet(prepared_descriptor, FloquetOptions{}, &workspace), InputError);
  FloquetWorkspace fresh(prepared_descriptor);
  const FloquetResult r = AnalyzeFloquet(prepared_descriptor, FloquetOptions{}, &fresh);
  EXPECT_EQ(r.status, FloquetStatus::kConverged) << r.message;
}

}  // namespace
}  // namespace design::floquet
