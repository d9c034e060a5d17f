// H∞ synthesis (SB10FD inside the γ bisection here), each case against an independent result:
//  - the published SLICOT example (TSB10FD, 6 states, γ = 15): the controller matrices as
//    printed in the SLICOT documentation (4 decimals; Octave's control package repeats them in
//    its hinfsyn tests);
//  - a scalar DGKF problem ẋ = a x + w1 + u, z = [x; u], y = x + w2, whose γ_opt solves
//    X(γ) = γ with X = 1/(√(a² + β) − a), β = 1 − γ⁻² (the Doyle–Glover conditions in closed
//    form: X = Y by symmetry, and ρ(XY) < γ²), found here by scalar bisection;
//  - the regularised two-mass plant: the controller handed to Octave, whose lft and norm of the
//    loop must give our closed-loop norm (and Octave's own hinfsyn, which stops at a larger γ
//    there, is reported, not compared);
//  - Octave's hinfsyn on the same 6-state plant (skipped when Octave or its control package is
//    absent), γ to 1e-3 relative;
//  - every synthesis: the closed loop formed in Eigen is stable and its norm by Hamiltonian
//    bisection lies in [γ_lower, γ] (so γ is met and the infeasible end is real);
//  - the D12 = D21 = 0 regularisation, the cheap start from a huge γ, and the errors that say
//    what to change (unstabilisable, an axis zero, rank-deficient D12, infeasible).

#include "design/hinf/synthesis.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "design/core/error.h"
#include "design/hinf/norm.h"

namespace design::hinf {
namespace {

constexpr double kPublishedTolerance = 1e-4;  // the documentation prints 4 decimals
constexpr double kGammaTolerance = 1e-3;      // relative: the γ bracket and Octave

// The 6-state plant of SLICOT's SB10FD example (n = 6, m = 5, np = 5, ncon = nmeas = 2).
GeneralizedPlant SlicotExamplePlant() {
  GeneralizedPlant p;
  p.system.A.resize(6, 6);
  p.system.A << -1, 0, 4, 5, -3, -2, -2, 4, -7, -2, 0, 3, -6, 9, -5, 0, 2, -1, -8, 4, 7, -1, -3, 0,
      2, 5, 8, -9, 1, -4, 3, -5, 8, 0, 2, -6;
  p.system.B.resize(6, 5);
  p.system.B << -3, -4, -2, 1, 0, 2, 0, 1, -5, 2, -5, -7, 0, 7, -2, 4, -6, 1, 1, -2, -3, 9, -8, 0,
      5, 1, -2, 3, -6, -2;
  p.system.C.resize(5, 6);
  p.system.C << 1, -1, 2, -4, 0, -3, -3, 0, 5, -1, 1, 1, -7, 5, 0, -8, 2, -2, 9, -3, 4, 0, 3, 7, 0,
      1, -2, 1, -6, -2;
  p.system.D.resize(5, 5);
  p.system.D << 1, -2, -3, 0, 0, 0, 4, 0, 1, 0, 5, -3, -4, 0, 1, 0, 1, 0, 1, -3, 0, 0, 1, 7, 1;
  p.num_controls = 2;
  p.num_measurements = 2;
  return p;
}

GeneralizedPlant ScalarDgkf(double a) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, a);
  const Eigen::MatrixXd B1 = (Eigen::MatrixXd(1, 2) << 1, 0).finished();
  const Eigen::MatrixXd B2 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  const Eigen::MatrixXd C1 = (Eigen::MatrixXd(2, 1) << 1, 0).finished();
  const Eigen::MatrixXd C2 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  const Eigen::MatrixXd D11 = Eigen::MatrixXd::Zero(2, 2);
  const Eigen::MatrixXd D12 = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  const Eigen::MatrixXd D21 = (Eigen::MatrixXd(1, 2) << 0, 1).finished();
  return MakeGeneralizedPlant(A, B1, B2, C1, C2, D11, D12, D21, Eigen::MatrixXd::Zero(1, 1));
}

// γ_opt of ScalarDgkf(a). With β = 1 − γ⁻² the X-Riccati equation 2aX − βX² + 1 = 0 has the
// stabilising root X = 1/(s − a), s = √(a² + β) > max(a, 0) (a − βX = −s < 0); Y = X by
// symmetry, and the third condition ρ(XY) < γ² is X < γ. X decreases with γ, so γ_opt is the
// root of X(γ) = γ, found by bisection on [1/√(1 + a²), 1e6].
double ScalarDgkfOptimum(double a) {
  auto f = [a](double g) {
    const double s2 = a * a + 1 - 1 / (g * g);
    const double s = s2 > 0 ? std::sqrt(s2) : 0.0;
    return s > std::max(a, 0.0) ? 1 / (s - a) - g : 1e300;
  };
  double lo = 1 / std::sqrt(1 + a * a), hi = 1e6;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Checks every synthesis must pass: a stabilising controller, and the closed loop's norm by
// the Eigen bisection inside [γ_lower, γ] up to the bisection's own accuracy.
void ExpectCertified(const GeneralizedPlant& plant, const HinfSynthesisResult& r) {
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.closed_loop_spectral_abscissa, 0.0);
  const StateSpace loop = LowerLft(r.synthesized_plant, r.controller);
  const HinfNormResult n = HinfNormByHamiltonianBisection(loop);
  ASSERT_TRUE(n.ok()) << n.message;
  EXPECT_LE(n.norm, r.gamma * (1 + 1e-9)) << "the controller does not meet gamma";
  EXPECT_GE(n.upper_bound, r.gamma_lower * (1 - 1e-9)) << "gamma_lower is not infeasible";
  EXPECT_LE(r.gamma / r.gamma_lower - 1, kGammaTolerance * (1 + 1e-9));
  // The loop of the plant as given (fewer channels) is no larger.
  const HinfNormResult given = HinfNorm(r.closed_loop);
  ASSERT_TRUE(given.ok()) << given.message;
  EXPECT_LE(given.norm, n.upper_bound * (1 + 1e-9));
  (void)plant;
}

TEST(HinfSynthesis, PublishedSlicotExampleControllerAtGamma15) {
  const GeneralizedPlant p = SlicotExamplePlant();
  const HinfSynthesisResult r = SynthesizeHinfAtGamma(p, 15.0);
  ASSERT_TRUE(r.ok()) << r.message;
  Eigen::MatrixXd ka(6, 6), kb(6, 2), kc(2, 6), kd(2, 2);
  ka << -2.8043, 14.7367, 4.6658, 8.1596, 0.0848, 2.5290, 4.6609, 3.2756, -3.5754, -2.8941, 0.2393,
      8.2920, -15.3127, 23.5592, -7.1229, 2.7599, 5.9775, -2.0285, -22.0691, 16.4758, 12.5523,
      -16.3602, 4.4300, -3.3168, 30.6789, -3.9026, -1.3868, 26.2357, -8.8267, 10.4860, -5.7429,
      0.0577, 10.8216, -11.2275, 1.5074, -10.7244;
  kb << -0.1581, -0.0793, -0.9237, -0.5718, 0.7984, 0.6627, 0.1145, 0.1496, -0.6743, -0.2376,
      0.0196, -0.7598;
  kc << -0.2480, -0.1713, -0.0880, 0.1534, 0.5016, -0.0730, 2.8810, -0.3658, 1.3007, 0.3945, 1.2244,
      2.5690;
  kd << 0.0554, 0.1334, -0.3195, 0.0333;
  const double worst = std::max(
      {(r.controller.A - ka).cwiseAbs().maxCoeff(), (r.controller.B - kb).cwiseAbs().maxCoeff(),
       (r.controller.C - kc).cwiseAbs().maxCoeff(), (r.controller.D - kd).cwiseAbs().maxCoeff()});
  EXPECT_LE(worst, kPublishedTolerance) << "worst entry against the published controller";
  RecordProperty("worst_entry_error", std::to_string(worst));
  std::printf("worst entry against the published controller: %.2e\n", worst);
  EXPECT_LT(r.closed_loop_spectral_abscissa, 0.0);
  EXPECT_LT(HinfNorm(r.closed_loop).norm, 15.0);
}

TEST(HinfSynthesis, ScalarDgkfProblemMatchesTheClosedForm) {
  for (const double a : {-1.0, 0.5, 1.0, 3.0}) {
    const GeneralizedPlant p = ScalarDgkf(a);
    const HinfSynthesisResult r = SynthesizeHinf(p);
    ExpectCertified(p, r);
    const double expected = ScalarDgkfOptimum(a);
    EXPECT_LE(r.gamma_lower, expected * (1 + 1e-9)) << "a = " << a;
    EXPECT_GE(r.gamma, expected * (1 - 1e-9)) << "a = " << a;
    EXPECT_NEAR(r.gamma, expected, kGammaTolerance * expected) << "a = " << a;
    EXPECT_EQ(r.control_weight_used, 0.0);  // D12, D21 full rank: no regularisation
  }
}

TEST(HinfSynthesis, SlicotExamplePlantIsCertifiedAndConvergesFromAHugeStart) {
  const GeneralizedPlant p = SlicotExamplePlant();
  const HinfSynthesisResult automatic = SynthesizeHinf(p);
  ExpectCertified(p, automatic);
  HinfSynthesisOptions o;
  o.initial_gamma = 1e10;
  const HinfSynthesisResult huge = SynthesizeHinf(p, o);
  ExpectCertified(p, huge);
  EXPECT_NEAR(huge.gamma, automatic.gamma, 2 * kGammaTolerance * automatic.gamma);
  // Geometric bisection: log2(log(1e10 / 1e-12 ...)/tol) steps, not log2(1e10 / tol).
  EXPECT_LE(huge.iterations, 30);
  EXPECT_EQ(huge.initial_gamma_used, 1e10);
  EXPECT_GT(automatic.cheap_lower_bound, 0.0);
  EXPECT_LE(automatic.cheap_lower_bound, automatic.gamma);
}

// Runs `script` in octave-cli; returns false (and the reason) when Octave or its control
// package is not there.
bool RunOctave(const std::string& script, std::string* output) {
  if (std::system("command -v octave-cli >/dev/null 2>&1") != 0) {
    *output = "octave-cli not found";
    return false;
  }
  // One file per test and process: ctest -j runs the Octave tests concurrently.
  const std::string path = ::testing::TempDir() + "hinf_octave_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           std::to_string(getpid()) + ".m";
  std::ofstream(path) << script;
  FILE* pipe = popen(("octave-cli -q --no-window-system " + path + " 2>/dev/null").c_str(), "r");
  if (!pipe) return false;
  char buf[4096];
  std::string out;
  while (fgets(buf, sizeof buf, pipe)) out += buf;
  pclose(pipe);
  *output = out;
  return out.find("RESULT") != std::string::npos;
}

std::string OctaveMatrix(const Eigen::MatrixXd& m) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) s << m(i, j) << (j + 1 < m.cols() ? " " : "");
    s << (i + 1 < m.rows() ? "; " : "");
  }
  s << "]";
  return s.str();
}

TEST(HinfSynthesis, GammaMatchesOctaveHinfsyn) {
  const GeneralizedPlant p = SlicotExamplePlant();
  const std::string script =
      "try\n pkg load control\ncatch\n disp('NOCONTROL'); exit(0);\nend\n"
      "P = ss(" +
      OctaveMatrix(p.system.A) + ", " + OctaveMatrix(p.system.B) + ", " + OctaveMatrix(p.system.C) +
      ", " + OctaveMatrix(p.system.D) + ");\n" +
      "[K, N, GAM] = hinfsyn(P, 2, 2, 'gmax', 1000, 'tolgam', 1e-7);\n"
      "printf('RESULT %.15g\\n', GAM);\n";
  std::string out;
  if (!RunOctave(script, &out)) GTEST_SKIP() << "Octave with the control package: " << out;
  double octave_gamma = 0;
  ASSERT_EQ(std::sscanf(out.substr(out.find("RESULT")).c_str(), "RESULT %lf", &octave_gamma), 1);
  HinfSynthesisOptions o;
  o.relative_tolerance = 1e-5;
  const HinfSynthesisResult r = SynthesizeHinf(p, o);
  ASSERT_TRUE(r.ok()) << r.message;
  const double closed_loop = HinfNorm(r.closed_loop).norm;
  const double err = std::abs(closed_loop - octave_gamma) / octave_gamma;
  EXPECT_LE(err, kGammaTolerance) << "ours " << closed_loop << " (gamma " << r.gamma << "), Octave "
                                  << octave_gamma;
  RecordProperty("relative_error", std::to_string(err));
  std::printf("gamma: ours %.10g (closed loop %.10g), Octave %.10g, rel. error %.2e\n", r.gamma,
              closed_loop, octave_gamma, err);
}

// A two-mass flexible plant with D12 = D21 = 0 (the thesis's situation): force on mass 1,
// displacement of mass 2 measured, disturbance force on mass 2, performance = both positions.
GeneralizedPlant SingularTwoMassPlant() {
  const double k = 4.0, c = 0.05;
  Eigen::MatrixXd A(4, 4);
  A << 0, 0, 1, 0, 0, 0, 0, 1, -k - 1, k, -c, c, k, -k, c, -c - 0.02;
  const Eigen::MatrixXd B1 = (Eigen::MatrixXd(4, 1) << 0, 0, 0, 1).finished();
  const Eigen::MatrixXd B2 = (Eigen::MatrixXd(4, 1) << 0, 0, 1, 0).finished();
  const Eigen::MatrixXd C1 = (Eigen::MatrixXd(2, 4) << 1, 0, 0, 0, 0, 1, 0, 0).finished();
  const Eigen::MatrixXd C2 = (Eigen::MatrixXd(1, 4) << 0, 1, 0, 0).finished();
  return MakeGeneralizedPlant(A, B1, B2, C1, C2, Eigen::MatrixXd::Zero(2, 1),
                              Eigen::MatrixXd::Zero(2, 1), Eigen::MatrixXd::Zero(1, 1),
                              Eigen::MatrixXd::Zero(1, 1));
}

TEST(HinfSynthesis, SingularPlantIsRegularisedAndTheEffectReported) {
  const GeneralizedPlant p = SingularTwoMassPlant();
  HinfSynthesisOptions never;
  never.regularization = Regularization::kNever;
  const HinfSynthesisResult refused = SynthesizeHinf(p, never);
  EXPECT_EQ(refused.status, SynthesisStatus::kRankCondition);
  EXPECT_NE(refused.message.find("Regularization"), std::string::npos) << refused.message;

  HinfSynthesisOptions o;
  o.control_weight = 1e-2;
  o.measurement_noise_weight = 1e-2;
  const HinfSynthesisResult r = SynthesizeHinf(p, o);
  ExpectCertified(p, r);
  EXPECT_EQ(r.control_weight_used, 1e-2);
  EXPECT_EQ(r.measurement_noise_weight_used, 1e-2);
  EXPECT_EQ(r.synthesized_plant.num_performance(), 3);
  EXPECT_EQ(r.synthesized_plant.num_disturbances(), 2);
  // Smaller weights: a subset of smaller channels, so gamma cannot grow (up to the tolerance).
  ASSERT_TRUE(std::isfinite(r.gamma_at_tenth_weights));
  EXPECT_LE(r.gamma_at_tenth_weights, r.gamma * (1 + 2 * kGammaTolerance));
  // The plant as given with this controller: its loop norm is below gamma.
  EXPECT_LT(HinfNorm(r.closed_loop).norm, r.gamma);
  std::printf("gamma(eps = 1e-2) = %.6g, gamma(eps = 1e-3) = %.6g\n", r.gamma,
              r.gamma_at_tenth_weights);
}

TEST(HinfSynthesis, RegularisedControllerIsConfirmedByOctave) {
  HinfSynthesisOptions o;
  o.control_weight = 1e-2;
  o.measurement_noise_weight = 1e-2;
  const HinfSynthesisResult r = SynthesizeHinf(SingularTwoMassPlant(), o);
  ASSERT_TRUE(r.ok()) << r.message;
  const StateSpace& p = r.synthesized_plant.system;
  const StateSpace& k = r.controller;
  const std::string script =
      "try\n pkg load control\ncatch\n disp('NOCONTROL'); exit(0);\nend\n"
      "P = ss(" +
      OctaveMatrix(p.A) + ", " + OctaveMatrix(p.B) + ", " + OctaveMatrix(p.C) + ", " +
      OctaveMatrix(p.D) + ");\nK = ss(" + OctaveMatrix(k.A) + ", " + OctaveMatrix(k.B) + ", " +
      OctaveMatrix(k.C) + ", " + OctaveMatrix(k.D) +
      ");\nN = lft(P, K);\n"
      "[K2, N2, G2] = hinfsyn(P, 1, 1, 'gmax', 1000, 'tolgam', 1e-6);\n"
      "printf('RESULT %.15g %.15g %.15g\\n', norm(N, inf), max(real(pole(N))), G2);\n";
  std::string out;
  if (!RunOctave(script, &out)) GTEST_SKIP() << "Octave with the control package: " << out;
  double octave_norm = 0, octave_pole = 0, octave_gamma = 0;
  ASSERT_EQ(std::sscanf(out.substr(out.find("RESULT")).c_str(), "RESULT %lf %lf %lf", &octave_norm,
                        &octave_pole, &octave_gamma),
            3);
  const double ours = HinfNorm(LowerLft(r.synthesized_plant, r.controller)).norm;
  EXPECT_LT(octave_pole, 0.0);
  EXPECT_NEAR(octave_norm, ours, 1e-6 * ours);
  EXPECT_LE(octave_norm, r.gamma);
  std::printf(
      "two-mass, eps 1e-2: our gamma %.6g, Octave's norm of our loop %.10g (ours "
      "%.10g); Octave's own hinfsyn stops at %.6g\n",
      r.gamma, octave_norm, ours, octave_gamma);
}

TEST(HinfSynthesis, FailuresSayWhatToChange) {
  // (A, B2) not stabilisable: the unstable mode x1 has no actuator.
  {
    const Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << 1, 0, 0, -1).finished();
    const GeneralizedPlant p = MakeGeneralizedPlant(
        A, Eigen::MatrixXd::Identity(2, 2), (Eigen::MatrixXd(2, 1) << 0, 1).finished(),
        Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2),
        Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1), Eigen::MatrixXd::Zero(2, 2),
        Eigen::MatrixXd::Zero(2, 1));
    const HinfSynthesisResult r = SynthesizeHinf(p);
    EXPECT_EQ(r.status, SynthesisStatus::kNotStabilizable);
    EXPECT_NE(r.message.find("actuator"), std::string::npos) << r.message;
  }
  // An integrator the performance output does not see: [A − jωI, B2; C1, D12] drops rank at 0.
  {
    const GeneralizedPlant p = MakeGeneralizedPlant(
        Eigen::MatrixXd::Zero(1, 1), (Eigen::MatrixXd(1, 2) << 1, 0).finished(),
        Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
        Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Ones(1, 1),
        (Eigen::MatrixXd(1, 2) << 0, 1).finished(), Eigen::MatrixXd::Zero(1, 1));
    const HinfSynthesisResult r = SynthesizeHinf(p);
    EXPECT_EQ(r.status, SynthesisStatus::kRankCondition);
    EXPECT_NE(r.message.find("INFO = 1"), std::string::npos) << r.message;
  }
  // Infeasible below max_gamma (the example's optimum is about 10).
  {
    HinfSynthesisOptions o;
    o.max_gamma = 5.0;
    const HinfSynthesisResult r = SynthesizeHinf(SlicotExamplePlant(), o);
    EXPECT_EQ(r.status, SynthesisStatus::kInfeasible);
    EXPECT_NE(r.message.find("max_gamma"), std::string::npos) << r.message;
  }
  // Bad input throws.
  GeneralizedPlant bad = SlicotExamplePlant();
  bad.num_controls = 5;
  EXPECT_THROW(SynthesizeHinf(bad), InputError);
  HinfSynthesisOptions o;
  o.relative_tolerance = 0;
  EXPECT_THROW(SynthesizeHinf(SlicotExamplePlant(), o), InputError);
}

}  // namespace
}  // namespace design::hinf
