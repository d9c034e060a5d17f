// Exact NCV chain kinematics against the closed-form U-joint law, the Z/W cancellation, the
// thesis's second-order expressions (Eq. 2.8, 2.10) and finite differences.
#include "design/coupling/ncv_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/coupling/dual.h"
#include "design/coupling/ncv_periodic_terms.h"

namespace design::coupling {
namespace {

// Prints an achieved error so the validation table (docs/validation/coupling.md) can quote it.
void Report(const char* what, double value) {
  std::printf("[ achieved ] %s = %.3e\n", what, value);
}

constexpr double kPi = units::kPi;
constexpr double kDeg = units::kDegToRad;

// Wraps an angle difference to (−π, π].
double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }

NcvChain SingleJoint(double v, double w, double psi = 0.0) {
  NcvChain c;
  c.joints.push_back({v, w, psi});
  return c;
}

// Output yoke angle (less ψ) of joint 0 at input angle θ with all elastic coordinates zero.
double SingleJointOutput(const NcvChain& chain, double theta) {
  const std::vector<double> q(static_cast<std::size_t>(chain.num_coordinates()), 0.0);
  return ComputeChainAngles(chain, StaticShaftFrames(chain), theta, q).output_yoke_angle[0];
}

// Round-off level of the exact law: atan2 of O(1) quantities.
constexpr double kExactTol = 1e-14;

TEST(NcvKinematics, SingleJointInPlaneBendFollowsTanLaw) {
  for (double beta_deg : {5.0, 30.0, 60.0}) {
    const double beta = beta_deg * kDeg;
    const NcvChain chain = SingleJoint(beta, 0.0);
    double worst = 0.0;
    for (int j = 0; j < 73; ++j) {
      const double a = 2.0 * kPi * j / 72.0 - 0.3;
      // tan α_out = tan α_in / cos β, on the branch continuous with α_out = α_in.
      const double ref = std::atan2(std::sin(a), std::cos(a) * std::cos(beta));
      worst = std::max(worst, std::abs(Wrap(SingleJointOutput(chain, a) - ref)));
    }
    Report("tan law, in-plane bend", worst);
    EXPECT_LT(worst, kExactTol) << "beta = " << beta_deg << " deg";
  }
}

TEST(NcvKinematics, SingleJointOutOfPlaneBendFollowsCosTanLaw) {
  // A bend in the n1–n3 plane puts the input cross-arm ⊥ the bend plane at α = 0:
  // tan α_out = cos β · tan α_in (the other yoke reference of the same law).
  const double beta = 35.0 * kDeg;
  const NcvChain chain = SingleJoint(0.0, beta);
  double worst = 0.0;
  for (int j = 0; j < 73; ++j) {
    const double a = 2.0 * kPi * j / 72.0 + 0.1;
    const double ref = std::atan2(std::sin(a) * std::cos(beta), std::cos(a));
    worst = std::max(worst, std::abs(Wrap(SingleJointOutput(chain, a) - ref)));
  }
  EXPECT_LT(worst, kExactTol);
}

TEST(NcvKinematics, ObliqueBendFollowsTanLawInItsOwnPlane) {
  // Bend β in the plane at χ from n1–n2 (θv = β cos χ, θw = β sin χ): the shortest-arc tilt
  // has no roll, so tan(α_out − χ) = tan(α_in − χ)/cos β exactly; the phase ψ shifts α_in.
  const double beta = 25.0 * kDeg, chi = 37.0 * kDeg, psi = 20.0 * kDeg;
  const NcvChain chain = SingleJoint(beta * std::cos(chi), beta * std::sin(chi), psi);
  double worst = 0.0;
  for (int j = 0; j < 73; ++j) {
    const double theta = 2.0 * kPi * j / 72.0;
    const double a = theta + psi - chi;
    const double ref = chi + std::atan2(std::sin(a), std::cos(a) * std::cos(beta)) - psi;
    worst = std::max(worst, std::abs(Wrap(SingleJointOutput(chain, theta) - ref)));
  }
  EXPECT_LT(worst, kExactTol);
}

TEST(NcvKinematics, SingleJointSpeedRatioSpansCosBetaToSecBeta) {
  // ω_out/ω_in = cos β / (1 − sin²β cos²α): max 1/cos β at α = 0, min cos β at α = 90°.
  using D = Dual<double, 1>;
  const double beta = 20.0 * kDeg;
  const NcvChain chain = SingleJoint(beta, 0.0);
  const auto frames = StaticShaftFrames(chain);
  const std::vector<D> q(static_cast<std::size_t>(chain.num_coordinates()), D(0.0));
  double worst = 0.0, lo = 1e9, hi = -1e9;
  for (int j = 0; j < 360; ++j) {
    const double a = 2.0 * kPi * j / 360.0;
    const D theta = D::Variable(a, 0);
    const double ratio = ComputeChainAngles(chain, frames, theta, q).load_angle.v[0];
    const double ref = std::cos(beta) / (1.0 - std::pow(std::sin(beta) * std::cos(a), 2));
    worst = std::max(worst, std::abs(ratio - ref));
    lo = std::min(lo, ratio);
    hi = std::max(hi, ratio);
  }
  Report("speed ratio", worst);
  Report("speed ratio max - 1/cos(beta)", std::abs(hi - 1.0 / std::cos(beta)));
  Report("speed ratio min - cos(beta)", std::abs(lo - std::cos(beta)));
  EXPECT_LT(worst, kExactTol);
  EXPECT_NEAR(hi, 1.0 / std::cos(beta), kExactTol);  // the grid holds α = 0 and 90°
  EXPECT_NEAR(lo, std::cos(beta), kExactTol);
}

// Load angle deviation f over one revolution, worst |f|.
double WorstDeviation(const NcvChain& chain) {
  const auto frames = StaticShaftFrames(chain);
  const std::vector<double> q(static_cast<std::size_t>(chain.num_coordinates()), 0.0);
  double worst = 0.0;
  for (int j = 0; j < 100; ++j) {
    worst = std::max(worst, std::abs(LoadAngleDeviation(chain, frames, 2.0 * kPi * j / 100.0, q)));
  }
  return worst;
}

TEST(NcvKinematics, ZAndWArrangementsWithNinetyDegreeRelativePhaseCancel) {
  // Both yokes on the intermediate shaft in one plane is ψ_B − ψ_A = 90° in this convention
  // (ψ refers the input side to the cross-arm, the output side to b2 = b3 × b1).
  const double beta = 20.0 * kDeg;
  for (double psi_a : {0.0, 33.0 * kDeg}) {
    for (double sign : {-1.0, 1.0}) {  // Z: ξ = −δ (parallel offset), W: ξ = +δ
      NcvChain chain;
      chain.joints = {{beta, 0.0, psi_a}, {sign * beta, 0.0, psi_a + 90.0 * kDeg}};
      Report("Z/W cancellation |f|", WorstDeviation(chain));
      EXPECT_LT(WorstDeviation(chain), kExactTol) << "sign " << sign << " psi_a " << psi_a;
    }
    // Same in the n1–n3 plane.
    NcvChain chain;
    chain.joints = {{0.0, beta, psi_a}, {0.0, -beta, psi_a + 90.0 * kDeg}};
    EXPECT_LT(WorstDeviation(chain), kExactTol);
  }
}

TEST(NcvKinematics, ZArrangementInPhaseDoublesTheFluctuation) {
  // ψ_B = ψ_A: yokes on the intermediate shaft 90° apart; tan φ2 = tan θ / cos²β.
  const double beta = 15.0 * kDeg;
  NcvChain chain;
  chain.joints = {{beta, 0.0, 0.0}, {-beta, 0.0, 0.0}};
  const auto frames = StaticShaftFrames(chain);
  const std::vector<double> q(static_cast<std::size_t>(chain.num_coordinates()), 0.0);
  double worst = 0.0;
  for (int j = 0; j < 73; ++j) {
    const double t = 2.0 * kPi * j / 72.0 + 0.05;
    const double ref = std::atan2(std::sin(t), std::cos(t) * std::pow(std::cos(beta), 2));
    worst =
        std::max(worst, std::abs(Wrap(ComputeChainAngles(chain, frames, t, q).load_angle - ref)));
  }
  EXPECT_LT(worst, kExactTol);
}

TEST(NcvKinematics, ThesisChapter3PhasingAddsTheOffsetJointsFluctuations) {
  // ψ = (0°, 90°, 0°), δ = −γ, ξ = 0 (PARAMETERS.md, Ch. 3): B is straight, so A and C have
  // relative phase 0 and tan φ_L = tan θ / cos²δ — the fluctuations add, they do not cancel.
  const double delta = 3.0 * kDeg;
  NcvChain chain;
  chain.joints = {{delta, 0.0, 0.0}, {0.0, 0.0, 90.0 * kDeg}, {-delta, 0.0, 0.0}};
  const auto frames = StaticShaftFrames(chain);
  const std::vector<double> q(static_cast<std::size_t>(chain.num_coordinates()), 0.0);
  double worst = 0.0;
  for (int j = 0; j < 73; ++j) {
    const double t = 2.0 * kPi * j / 72.0 + 0.05;
    const double ref = std::atan2(std::sin(t), std::cos(t) * std::pow(std::cos(delta), 2));
    worst =
        std::max(worst, std::abs(Wrap(ComputeChainAngles(chain, frames, t, q).load_angle - ref)));
  }
  EXPECT_LT(worst, kExactTol);
}

// Second-order single-joint law (Eq. 2.8 in this convention; derivation in
// docs/ncv-conventions.md, BCH of the three tilts): input slopes (v1, w1), output (v2, w2).
double SecondOrderJoint(double tv, double tw, double v1, double w1, double v2, double w2,
                        double alpha) {
  const double bv = tv + v2 - v1, bw = tw + w2 - w1;
  return 0.5 * ((tw + w2) * (v1 + v2) - (tv + v2) * (w1 + w2)) +
         0.25 * std::sin(2 * alpha) * (bv * bv - bw * bw) - 0.5 * std::cos(2 * alpha) * bv * bw;
}

// Successive application of the second-order law along the chain (thesis Ch. 2.4).
double SecondOrderChain(const NcvChain& chain, double theta, const std::vector<double>& q) {
  auto at = [&q](int i) { return q[static_cast<std::size_t>(i)]; };
  double f = at(TwistIndex(0));
  for (int p = 0; p < chain.num_joints(); ++p) {
    const NcvJoint& j = chain.joints[static_cast<std::size_t>(p)];
    f += SecondOrderJoint(j.misalignment_v_rad, j.misalignment_w_rad,
                          at(SlopeIndex(p, JointSide::kInput, SlopePlane::kV)),
                          at(SlopeIndex(p, JointSide::kInput, SlopePlane::kW)),
                          at(SlopeIndex(p, JointSide::kOutput, SlopePlane::kV)),
                          at(SlopeIndex(p, JointSide::kOutput, SlopePlane::kW)),
                          theta + f + j.phase_rad);
    f += at(TwistIndex(p + 1));
  }
  return f;
}

// Worst |exact − second order| over θ for a chain whose angles and slopes scale with eps.
double SecondOrderError(double eps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  NcvChain chain;
  chain.joints = {{eps * u(rng), eps * u(rng), 0.0},
                  {eps * u(rng), eps * u(rng), 90.0 * kDeg},
                  {eps * u(rng), eps * u(rng), 10.0 * kDeg}};
  std::vector<double> q(static_cast<std::size_t>(chain.num_coordinates()));
  for (auto& x : q) x = 0.5 * eps * u(rng);
  // Twists (windups) need not be small: the law is exact in them.
  for (int s = 0; s < chain.num_shafts(); ++s)
    q[static_cast<std::size_t>(TwistIndex(s))] = 0.3 * u(rng);
  const auto frames = StaticShaftFrames(chain);
  double worst = 0.0;
  for (int j = 0; j < 64; ++j) {
    const double t = kPi * j / 64.0;
    worst = std::max(
        worst, std::abs(LoadAngleDeviation(chain, frames, t, q) - SecondOrderChain(chain, t, q)));
  }
  return worst;
}

TEST(NcvKinematics, SmallAngleLimitIsTheSecondOrderLawWithFourthOrderError) {
  const double e1 = SecondOrderError(0.04), e2 = SecondOrderError(0.02);
  // The expansion's remainder is O(ε⁴): halving ε must divide it by about 16.
  Report("second-order chain error at eps=0.04", e1);
  Report("second-order chain error ratio eps 0.04/0.02", e1 / e2);
  EXPECT_GT(e1 / e2, 12.0) << e1 << " " << e2;
  EXPECT_LT(e1, 0.04 * 0.04 * 0.04 * 0.04);  // coefficient below 1 for these magnitudes
}

TEST(NcvKinematics, SingleJointSmallAngleMatchesBetaSquaredOverFour) {
  // φ_out ≈ φ_in + (β²/4) sin 2φ_in (input yoke in the bend plane at φ_in = 0).
  const double beta = 1.0 * kDeg;
  const NcvChain chain = SingleJoint(beta, 0.0);
  double worst = 0.0;
  for (int j = 0; j < 50; ++j) {
    const double t = kPi * j / 50.0;
    worst = std::max(
        worst, std::abs(SingleJointOutput(chain, t) - t - beta * beta / 4.0 * std::sin(2 * t)));
  }
  // Remainder: next harmonic tan⁴(β/2)/2 plus β⁴ corrections, ~1e-8 at 1°.
  Report("beta^2/4 sin 2phi at 1 deg", worst);
  EXPECT_LT(worst, 0.2 * std::pow(beta, 4));
}

TEST(NcvKinematics, JointAMatchesThesisEq210) {
  // Eq. 2.10 (rigid input shaft, shaft-1 slopes v'_1A, w'_1A at A, ψ_A = 0):
  //   Θ⁰ = ½[δ2(δ3 + v') − δ3(δ2 + w')], Θˢ = ¼[(δ3 + v')² − (δ2 + w')²],
  //   Θᶜ = −½(δ3 + v')(δ2 + w'),  φ1 = Ω0 t + Θ⁰ + Θˢ sin 2Ω0t + Θᶜ cos 2Ω0t.
  const double d3 = 2.0 * kDeg, d2 = -1.5 * kDeg, vp = 0.3 * kDeg, wp = 0.2 * kDeg;
  const NcvChain chain = SingleJoint(d3, d2);
  std::vector<double> q(static_cast<std::size_t>(chain.num_coordinates()), 0.0);
  q[static_cast<std::size_t>(SlopeIndex(0, JointSide::kOutput, SlopePlane::kV))] = vp;
  q[static_cast<std::size_t>(SlopeIndex(0, JointSide::kOutput, SlopePlane::kW))] = wp;
  const auto frames = StaticShaftFrames(chain);
  const int m = 32;
  double mean = 0.0, s1 = 0.0, c1 = 0.0;
  for (int j = 0; j < m; ++j) {
    const double t = kPi * j / m;
    const double f = LoadAngleDeviation(chain, frames, t, q);
    mean += f / m;
    s1 += 2.0 * f * std::sin(2 * t) / m;
    c1 += 2.0 * f * std::cos(2 * t) / m;
  }
  const double bv = d3 + vp, bw = d2 + wp;
  const double eps4 = std::pow(std::hypot(bv, bw), 4);  // size of the neglected terms
  // Measured remainder ≈ 0.03 ε⁴; the bound 0.1 ε⁴ is far below the terms (30–100 ε⁴).
  Report("Eq 2.10 mean", std::abs(mean - 0.5 * (d2 * bv - d3 * bw)));
  Report("Eq 2.10 sin", std::abs(s1 - 0.25 * (bv * bv - bw * bw)));
  Report("Eq 2.10 cos", std::abs(c1 + 0.5 * bv * bw));
  Report("Eq 2.10 eps^4", eps4);
  EXPECT_NEAR(mean, 0.5 * (d2 * bv - d3 * bw), 0.1 * eps4);
  EXPECT_NEAR(s1, 0.25 * (bv * bv - bw * bw), 0.1 * eps4);
  EXPECT_NEAR(c1, -0.5 * bv * bw, 0.1 * eps4);
}

TEST(NcvKinematics, AutomaticDerivativesMatchCentralFiniteDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  NcvChain chain;
  chain.joints = {{6.0 * kDeg, -2.0 * kDeg, 0.0},
                  {-1.0 * kDeg, 3.0 * kDeg, 90.0 * kDeg},
                  {-5.0 * kDeg, 1.0 * kDeg, 0.0}};
  const int n = chain.num_coordinates();
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = 0.01 * u(rng);
  q[TwistIndex(1)] = 0.1;
  q[TwistIndex(2)] = -0.15;
  const auto frames = StaticShaftFrames(chain);
  auto f = [&](double t, const Eigen::VectorXd& x) {
    return LoadAngleDeviation(chain, frames, t, std::vector<double>(x.data(), x.data() + x.size()));
  };
  double worst_g = 0.0, worst_h = 0.0;
  for (double t : {0.0, 0.4, 1.3, 2.9}) {
    const KinematicDerivatives d = ComputeKinematicDerivatives(chain, t, q);
    EXPECT_NEAR(d.deviation, f(t, q), 1e-15);
    const double hg = 1e-6, hh = 1e-4;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
      e[i] = 1.0;
      const double gi = (f(t, q + hg * e) - f(t, q - hg * e)) / (2 * hg);
      worst_g = std::max(worst_g, std::abs(gi - d.gradient[i]));
      for (int k = 0; k < n; ++k) {
        Eigen::VectorXd ek = Eigen::VectorXd::Zero(n);
        ek[k] = 1.0;
        const double hik = (f(t, q + hh * e + hh * ek) - f(t, q + hh * e - hh * ek) -
                            f(t, q - hh * e + hh * ek) + f(t, q - hh * e - hh * ek)) /
                           (4 * hh * hh);
        worst_h = std::max(worst_h, std::abs(hik - d.hessian(i, k)));
      }
    }
  }
  Report("AD vs FD gradient", worst_g);
  Report("AD vs FD Hessian", worst_h);
  EXPECT_LT(worst_g, 1e-9);  // central difference: h² f''' + ε/h ≈ 1e-10
  EXPECT_LT(worst_h, 1e-6);  // 4-point second difference: h² f'''' + ε/h² ≈ 1e-8
}

TEST(NcvKinematics, InfluenceCoefficientsAndValidation) {
  NcvChain chain;
  chain.joints.resize(3);
  SetMisalignmentFromInfluenceCoefficients(8.0 * kDeg, 4.0 * kDeg, {0.748, 0.498, 0.249},
                                           {0.735, 0.458, 0.231}, &chain);
  EXPECT_DOUBLE_EQ(chain.joints[1].misalignment_v_rad, 0.498 * 8.0 * kDeg);
  EXPECT_DOUBLE_EQ(chain.joints[2].misalignment_w_rad, 0.231 * 4.0 * kDeg);
  std::string error;
  EXPECT_TRUE(chain.IsValid(&error));
  chain.joints[1].misalignment_v_rad = 85.0 * kDeg;
  EXPECT_FALSE(chain.IsValid(&error));
  EXPECT_NE(error.find("joints[1]"), std::string::npos);
  EXPECT_THROW(SetMisalignmentFromInfluenceCoefficients(0.1, 0.1, {1.0}, {1.0}, &chain),
               InputError);
  EXPECT_FALSE(NcvChain{}.IsValid(&error));
}

}  // namespace
}  // namespace design::coupling
