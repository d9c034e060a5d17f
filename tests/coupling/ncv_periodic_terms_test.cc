// Periodic NCV terms against the exact U-joint Fourier series, closed-form Hessians, direct
// evaluation, and finite differences of the nonlinear load-inertia / load-torque forces.
#include "design/coupling/ncv_periodic_terms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::coupling {
namespace {

// Prints an achieved error so the validation table (docs/validation/coupling.md) can quote it.
void Report(const char* what, double value) {
  std::printf("[ achieved ] %s = %.3e\n", what, value);
}

constexpr double kPi = units::kPi;
constexpr double kDeg = units::kDegToRad;

// Largest |entry| of harmonics k ≥ 1 of a series.
double PeriodicPart(const PeriodicMatrix& p) {
  double m = 0.0;
  for (int k = 1; k <= p.num_harmonics(); ++k) m = std::max(m, p.MaxAbsCoefficient(k));
  return m;
}

// The AH-64 chain of Configuration I: Table 4.3 influence coefficients, ψ = (0°, 90°, 0°).
NcvChain Ah64Chain(double overall_v, double overall_w) {
  NcvChain chain;
  chain.joints = {{0.0, 0.0, 0.0}, {0.0, 0.0, 90.0 * kDeg}, {0.0, 0.0, 0.0}};
  SetMisalignmentFromInfluenceCoefficients(overall_v, overall_w, {0.748, 0.498, 0.249},
                                           {0.735, 0.458, 0.231}, &chain);
  return chain;
}

TEST(NcvPeriodicTerms, SingleJointSeriesIsTheExactUJointExpansion) {
  // tan α_out = tan α_in / cos β  ⇔  α_out = α_in + Σ_k (q^k / k) sin 2kα_in, q = tan²(β/2).
  const double beta = 40.0 * kDeg;
  NcvChain chain;
  chain.joints = {{beta, 0.0, 0.0}};
  const NcvPeriodicTerms t = ComputeNcvPeriodicTerms(chain, NcvOperatingPoint{});
  ASSERT_EQ(t.status, NcvTermsStatus::kConverged) << t.message;
  const double q = std::pow(std::tan(beta / 2), 2);
  // Harmonics kept: those with q^k/k above 1e-12 of the largest coefficient (the g and H
  // groups decay like k q^k and k² q^k, so they may keep a few more).
  int expected_k = 1;
  while (std::pow(q, expected_k + 1) / (expected_k + 1) > 1e-12 * q) ++expected_k;
  EXPECT_GE(t.kinematic_harmonics, expected_k);
  EXPECT_LE(t.kinematic_harmonics, expected_k + 4);
  double worst = std::abs(t.deviation.mean()(0, 0));
  for (int k = 1; k <= t.deviation.num_harmonics(); ++k) {
    worst = std::max(worst, std::abs(t.deviation.sin(k)(0, 0) - std::pow(q, k) / k));
    worst = std::max(worst, std::abs(t.deviation.cos(k)(0, 0)));
  }
  Report("U-joint series coefficients", worst);
  Report("U-joint series aliasing", t.aliasing_error);
  std::printf("[ achieved ] K = %d (expected >= %d), M = %d\n", t.kinematic_harmonics, expected_k,
              t.num_samples);
  EXPECT_LT(worst, 1e-15);
  EXPECT_LT(t.aliasing_error, 1e-13);
  EXPECT_LT(t.tail, 1e-12);
}

TEST(NcvPeriodicTerms, FourierSeriesReconstructsDirectEvaluationOffGrid) {
  NcvChain chain = Ah64Chain(8.0 * kDeg, -5.0 * kDeg);
  NcvOperatingPoint op;
  op.shaft_speed_rad_s = 4815.0 * units::kRpmToRadPerS;
  op.load_inertia_kg_m2 = 12.5;
  op.load_torque_N_m = 488.0;
  op.equilibrium = Eigen::VectorXd::Zero(chain.num_coordinates());
  op.equilibrium[TwistIndex(1)] = 0.05;
  op.equilibrium[TwistIndex(2)] = 0.04;
  op.equilibrium[SlopeIndex(1, JointSide::kInput, SlopePlane::kV)] = 2e-3;
  const NcvPeriodicTerms t = ComputeNcvPeriodicTerms(chain, op);
  ASSERT_EQ(t.status, NcvTermsStatus::kConverged) << t.message;
  double worst_f = 0.0, worst_g = 0.0, worst_h = 0.0, worst_m = 0.0, worst_k = 0.0;
  for (int j = 0; j < 23; ++j) {
    const double theta = 0.137 + kPi * j / 23.0;  // off the sample grid
    const KinematicDerivatives d = ComputeKinematicDerivatives(chain, theta, op.equilibrium);
    worst_f = std::max(worst_f, std::abs(t.deviation.Evaluate(theta)(0, 0) - d.deviation));
    worst_g = std::max(worst_g, (t.gradient.Evaluate(theta) - d.gradient).cwiseAbs().maxCoeff());
    worst_h = std::max(worst_h, (t.hessian.Evaluate(theta) - d.hessian).cwiseAbs().maxCoeff());
    const Eigen::MatrixXd m_ref = op.load_inertia_kg_m2 * d.gradient * d.gradient.transpose();
    worst_m = std::max(worst_m, (t.inertia_mass.Evaluate(theta) - m_ref).cwiseAbs().maxCoeff());
    const Eigen::MatrixXd k_ref = op.load_torque_N_m * d.hessian;  // T' = 0: K_Γ = T_L H
    worst_k = std::max(worst_k, (t.torque_stiffness.Evaluate(theta) - k_ref).cwiseAbs().maxCoeff());
  }
  // Relative tolerance 1e-12 per harmonic, ~10 harmonics: reconstruction within 1e-11.
  Report("reconstruction f (rel)", worst_f / t.deviation.MaxAbsCoefficient());
  Report("reconstruction g (rel)", worst_g / t.gradient.MaxAbsCoefficient());
  Report("reconstruction H (rel)", worst_h / t.hessian.MaxAbsCoefficient());
  Report("reconstruction M (rel)", worst_m / t.inertia_mass.MaxAbsCoefficient());
  Report("reconstruction K_Gamma (rel)", worst_k / t.torque_stiffness.MaxAbsCoefficient());
  std::printf("[ achieved ] %s\n", t.message.c_str());
  EXPECT_LT(worst_f, 1e-11 * t.deviation.MaxAbsCoefficient());
  EXPECT_LT(worst_g, 1e-11 * t.gradient.MaxAbsCoefficient());
  EXPECT_LT(worst_h, 1e-11 * t.hessian.MaxAbsCoefficient());
  EXPECT_LT(worst_m, 1e-11 * t.inertia_mass.MaxAbsCoefficient());
  EXPECT_LT(worst_k, 1e-11 * t.torque_stiffness.MaxAbsCoefficient());
  EXPECT_LT(t.aliasing_error, 1e-12);
}

TEST(NcvPeriodicTerms, ZeroMisalignmentAndZeroTorqueGiveNoPeriodicTerms) {
  NcvChain chain = Ah64Chain(0.0, 0.0);
  NcvOperatingPoint op;
  op.shaft_speed_rad_s = 500.0;
  op.load_inertia_kg_m2 = 12.5;
  const NcvPeriodicTerms t = ComputeNcvPeriodicTerms(chain, op);
  const double scale = op.load_inertia_kg_m2 * op.shaft_speed_rad_s * op.shaft_speed_rad_s;
  for (const PeriodicMatrix* p :
       {&t.inertia_mass, &t.inertia_damping, &t.inertia_stiffness, &t.inertia_forcing,
        &t.torque_damping, &t.torque_stiffness, &t.torque_forcing}) {
    EXPECT_LE(PeriodicPart(*p), 1e-14 * scale);
  }
  EXPECT_LE(t.inertia_damping.MaxAbsCoefficient(), 1e-14 * scale);
  EXPECT_LE(t.inertia_stiffness.MaxAbsCoefficient(), 1e-14 * scale);
  EXPECT_LE(t.inertia_forcing.MaxAbsCoefficient(), 1e-14 * scale);
  // M_Δ = J_L 1 1ᵀ on the twists (the load angle is their sum), zero on the slopes.
  const int n = chain.num_coordinates();
  Eigen::VectorXd ones = Eigen::VectorXd::Zero(n);
  for (int s = 0; s < chain.num_shafts(); ++s) ones[TwistIndex(s)] = 1.0;
  const Eigen::MatrixXd m_ref = op.load_inertia_kg_m2 * ones * ones.transpose();
  EXPECT_LT((t.inertia_mass.mean() - m_ref).cwiseAbs().maxCoeff(), 1e-14);
  // In model coordinates z = (windup of shaft 1, absolute twist of the load) with
  // τ1 = z1, τ2 = z2 − z1 (input and output shafts rigid): J_L sits on the load DOF alone.
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n, 2);
  s(TwistIndex(1), 0) = 1.0;
  s(TwistIndex(2), 0) = -1.0;
  s(TwistIndex(2), 1) = 1.0;
  const NcvPeriodicTerms tm = ToModelCoordinates(t, s);
  Eigen::Matrix2d expected = Eigen::Matrix2d::Zero();
  expected(1, 1) = op.load_inertia_kg_m2;
  EXPECT_LT((tm.inertia_mass.mean() - expected).cwiseAbs().maxCoeff(), 1e-14);
}

// Exact Hessian of f at zero slopes and zero misalignment for one joint whose input cross-arm
// stands at α (from the second-order law, exact for a quadratic form): entries on
// (v_in, w_in, v_out, w_out).
Eigen::Matrix4d JointHessianAtZero(double alpha) {
  const double s2 = std::sin(2 * alpha), c2 = std::cos(2 * alpha);
  Eigen::Matrix4d h;
  // order: vi, wi, vo, wo
  h << 0.5 * s2, -0.5 * c2, -0.5 * s2, 0.5 * c2 + 0.5,  //
      -0.5 * c2, -0.5 * s2, 0.5 * c2 - 0.5, 0.5 * s2,   //
      -0.5 * s2, 0.5 * c2 - 0.5, 0.5 * s2, -0.5 * c2,   //
      0.5 * c2 + 0.5, 0.5 * s2, -0.5 * c2, -0.5 * s2;
  return h;
}

TEST(NcvPeriodicTerms, TorqueAloneGivesPeriodicStiffnessFromSlopeProducts) {
  NcvChain chain;
  chain.joints = {{0.0, 0.0, 0.0}, {0.0, 0.0, 90.0 * kDeg}};
  NcvOperatingPoint op;
  op.shaft_speed_rad_s = 300.0;
  op.load_inertia_kg_m2 = 12.5;
  op.load_torque_N_m = 488.0;
  const int n = chain.num_coordinates();
  op.equilibrium = Eigen::VectorXd::Zero(n);
  op.equilibrium[TwistIndex(1)] = 0.07;  // static windup shifts joint B's phase
  const NcvPeriodicTerms t = ComputeNcvPeriodicTerms(chain, op);
  EXPECT_GT(PeriodicPart(t.torque_stiffness), 0.49 * op.load_torque_N_m);
  double worst = 0.0;
  for (double theta : {0.0, 0.3, 1.1, 2.5}) {
    Eigen::MatrixXd h_ref = Eigen::MatrixXd::Zero(n, n);
    for (int p = 0; p < 2; ++p) {
      const double alpha = theta + chain.joints[static_cast<std::size_t>(p)].phase_rad +
                           (p == 1 ? op.equilibrium[TwistIndex(1)] : 0.0);
      const int i0 = SlopeIndex(p, JointSide::kInput, SlopePlane::kV);
      h_ref.block(i0, i0, 4, 4) = JointHessianAtZero(alpha);
    }
    worst = std::max(
        worst,
        (t.torque_stiffness.Evaluate(theta) - op.load_torque_N_m * h_ref).cwiseAbs().maxCoeff());
  }
  Report("torque-only K_Gamma vs closed form (rel T)", worst / op.load_torque_N_m);
  EXPECT_LT(worst, 1e-12 * op.load_torque_N_m);
  // No misalignment: the inertia terms stay constant, and M_Δ is J_L on the twists.
  EXPECT_LE(PeriodicPart(t.inertia_mass), 1e-14 * op.load_inertia_kg_m2);
  EXPECT_EQ(t.inertia_stiffness.MaxAbsCoefficient(), 0.0);  // round-off chopped
}

// Nonlinear generalised forces (moved to the left-hand side) of the load inertia and the
// speed-dependent load torque, G = J_L φ̈_L ∇φ_L + T_L(φ̇_L) ∇φ_L, built by finite differences
// of the exact double-precision kinematics only (no AD, no Fourier series).
class NonlinearLoadForces {
 public:
  NonlinearLoadForces(const NcvChain& chain, const NcvOperatingPoint& op)
      : chain_(chain), frames_(StaticShaftFrames(chain)), op_(op) {}

  double F(double t, const Eigen::VectorXd& q) const {
    return LoadAngleDeviation(chain_, frames_, op_.shaft_speed_rad_s * t,
                              std::vector<double>(q.data(), q.data() + q.size()));
  }
  // 4th-order central differences in q.
  Eigen::VectorXd Gradient(double t, const Eigen::VectorXd& q) const {
    const double h = 1e-3;
    Eigen::VectorXd g(q.size());
    for (int i = 0; i < q.size(); ++i) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(q.size());
      e[i] = h;
      g[i] = (-F(t, q + 2 * e) + 8 * F(t, q + e) - 8 * F(t, q - e) + F(t, q - 2 * e)) / (12 * h);
    }
    return g;
  }
  // G at time t0 on the trajectory q(s) = qbar + a + b s + c s²/2, s = t − t0.
  Eigen::VectorXd G(double t0, const Eigen::VectorXd& qbar, const Eigen::VectorXd& a,
                    const Eigen::VectorXd& b, const Eigen::VectorXd& c) const {
    const double h = 0.02 / op_.shaft_speed_rad_s;  // 0.02 rad of input angle
    double f[5];
    for (int i = -2; i <= 2; ++i) {
      const double s = i * h;
      f[i + 2] = F(t0 + s, qbar + a + b * s + 0.5 * c * s * s);
    }
    const double fdot = (-f[4] + 8 * f[3] - 8 * f[1] + f[0]) / (12 * h);
    const double fddot = (-f[4] + 16 * f[3] - 30 * f[2] + 16 * f[1] - f[0]) / (12 * h * h);
    const double load_speed = op_.shaft_speed_rad_s + fdot;
    const double torque = op_.load_torque_N_m +
                          op_.load_torque_speed_slope_N_m_s * (load_speed - op_.shaft_speed_rad_s);
    return (op_.load_inertia_kg_m2 * fddot + torque) * Gradient(t0, qbar + a);
  }

 private:
  NcvChain chain_;
  std::vector<Mat3<double>> frames_;
  NcvOperatingPoint op_;
};

TEST(NcvPeriodicTerms, LinearisedTermsMatchFiniteDifferencesOfNonlinearForces) {
  NcvChain chain = Ah64Chain(8.0 * kDeg, 6.0 * kDeg);
  NcvOperatingPoint op;
  op.shaft_speed_rad_s = 4815.0 * units::kRpmToRadPerS;
  op.load_inertia_kg_m2 = 12.5;
  op.load_torque_N_m = 488.0;
  op.load_torque_speed_slope_N_m_s = 2.0 * op.load_torque_N_m / op.shaft_speed_rad_s;
  const int n = chain.num_coordinates();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  op.equilibrium = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) op.equilibrium[i] = 2e-3 * u(rng);
  op.equilibrium[TwistIndex(1)] = 0.06;
  op.equilibrium[TwistIndex(2)] = 0.05;
  const NcvPeriodicTerms t = ComputeNcvPeriodicTerms(chain, op);
  ASSERT_EQ(t.status, NcvTermsStatus::kConverged) << t.message;
  const PeriodicMatrix mass = t.Mass(), damping = t.Damping(), stiffness = t.Stiffness(),
                       forcing = t.Forcing();
  const NonlinearLoadForces nl(chain, op);
  const double eps = 1e-4;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  double worst_m = 0, worst_c = 0, worst_k = 0, worst_f = 0;
  for (double theta0 : {0.1, 0.9, 2.0, 2.8}) {
    const double t0 = theta0 / op.shaft_speed_rad_s;
    Eigen::MatrixXd m_fd(n, n), c_fd(n, n), k_fd(n, n);
    // Velocity and acceleration perturbations scaled by Ω0 and Ω0² so that they stand out of
    // the round-off of φ̈_L (G is exactly linear in q̈ and even terms in q̇ cancel centrally).
    const double w = op.shaft_speed_rad_s;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
      e[i] = eps;
      m_fd.col(i) = (nl.G(t0, op.equilibrium, zero, zero, w * w * e) -
                     nl.G(t0, op.equilibrium, zero, zero, -w * w * e)) /
                    (2 * eps * w * w);
      c_fd.col(i) = (nl.G(t0, op.equilibrium, zero, w * e, zero) -
                     nl.G(t0, op.equilibrium, zero, -w * e, zero)) /
                    (2 * eps * w);
      k_fd.col(i) =
          (nl.G(t0, op.equilibrium, e, zero, zero) - nl.G(t0, op.equilibrium, -e, zero, zero)) /
          (2 * eps);
    }
    const Eigen::VectorXd g0 = nl.G(t0, op.equilibrium, zero, zero, zero);
    worst_m = std::max(worst_m, (mass.Evaluate(theta0) - m_fd).cwiseAbs().maxCoeff());
    worst_c = std::max(worst_c, (damping.Evaluate(theta0) - c_fd).cwiseAbs().maxCoeff());
    worst_k = std::max(worst_k, (stiffness.Evaluate(theta0) - k_fd).cwiseAbs().maxCoeff());
    worst_f = std::max(worst_f, (forcing.Evaluate(theta0) + g0).cwiseAbs().maxCoeff());
  }
  // Finite-difference error (stencils of 4th order in time and q, central in ε) ≈ 1e-8 of
  // each matrix's size; the bound 1e-6 leaves margin and still catches any missing term.
  Report("FD nonlinear M (rel)", worst_m / mass.MaxAbsCoefficient());
  Report("FD nonlinear C (rel)", worst_c / damping.MaxAbsCoefficient());
  Report("FD nonlinear K (rel)", worst_k / stiffness.MaxAbsCoefficient());
  Report("FD nonlinear F (rel)", worst_f / forcing.MaxAbsCoefficient());
  EXPECT_LT(worst_m, 1e-6 * mass.MaxAbsCoefficient());
  EXPECT_LT(worst_c, 1e-6 * damping.MaxAbsCoefficient());
  EXPECT_LT(worst_k, 1e-6 * stiffness.MaxAbsCoefficient());
  EXPECT_LT(worst_f, 1e-6 * forcing.MaxAbsCoefficient());
}

TEST(NcvPeriodicTerms, StandingShaftKeepsOnlyTheAngleDependentInertiaAndTorqueTerms) {
  NcvChain chain = Ah64Chain(8.0 * kDeg, 0.0);
  NcvOperatingPoint op;
  op.load_inertia_kg_m2 = 12.5;
  op.load_torque_N_m = 100.0;
  const NcvPeriodicTerms t = ComputeNcvPeriodicTerms(chain, op);  // Ω0 = 0
  EXPECT_EQ(t.inertia_damping.MaxAbsCoefficient(), 0.0);
  EXPECT_EQ(t.inertia_stiffness.MaxAbsCoefficient(), 0.0);
  EXPECT_EQ(t.inertia_forcing.MaxAbsCoefficient(), 0.0);
  EXPECT_GT(PeriodicPart(t.inertia_mass), 1e-3 * op.load_inertia_kg_m2);  // depends on θ0
  EXPECT_GT(PeriodicPart(t.torque_stiffness), 0.1 * op.load_torque_N_m);
}

TEST(NcvPeriodicTerms, StaticWindupCarriesTheLoadTorque) {
  const std::vector<double> k = {2e4, 3e4, 4e4, 5e4};
  const double torque = 488.0;
  NcvChain aligned = Ah64Chain(0.0, 0.0);
  const Eigen::VectorXd q0 = StaticWindup(aligned, k, torque);
  for (int s = 0; s < 4; ++s) {
    // The load resists: the twist balances −T0 ∂φ_L/∂τ, so the output end lags.
    EXPECT_NEAR(q0[TwistIndex(s)], -torque / k[static_cast<std::size_t>(s)], 1e-15);
  }
  // Misaligned: the input shaft carries T ⟨1 + f_θ⟩ = T, the output shaft T exactly; the
  // intermediate shafts differ from T by O(β⁴) only.
  NcvChain bent = Ah64Chain(8.0 * kDeg, 6.0 * kDeg);
  const Eigen::VectorXd q1 = StaticWindup(bent, k, torque);
  EXPECT_NEAR(q1[TwistIndex(0)], -torque / k[0], 1e-14);
  EXPECT_NEAR(q1[TwistIndex(3)], -torque / k[3], 1e-14);
  for (int s = 1; s <= 2; ++s) {
    const double ref = -torque / k[static_cast<std::size_t>(s)];
    EXPECT_NEAR(q1[TwistIndex(s)], ref, std::pow(8.0 * kDeg, 4) * std::abs(ref));
  }
  // A rigid shaft (infinite stiffness) gets no windup.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(StaticWindup(bent, {inf, 3e4, 4e4, inf}, torque)[TwistIndex(0)], 0.0);
}

TEST(NcvPeriodicTerms, AssemblyFromOneKinematicSeriesServesEverySpeed) {
  NcvChain chain = Ah64Chain(4.0 * kDeg, 2.0 * kDeg);
  const NcvKinematicSeries series = ComputeNcvKinematicSeries(chain, {});
  for (double speed : {0.0, 200.0, 504.0}) {
    NcvOperatingPoint op;
    op.shaft_speed_rad_s = speed;
    op.load_inertia_kg_m2 = 12.5;
    op.load_torque_N_m = 300.0;
    const NcvPeriodicTerms direct = ComputeNcvPeriodicTerms(chain, op);
    const NcvPeriodicTerms reused = AssembleNcvPeriodicTerms(series, op);
    for (double theta : {0.2, 1.7}) {
      EXPECT_EQ((direct.Stiffness().Evaluate(theta) - reused.Stiffness().Evaluate(theta))
                    .cwiseAbs()
                    .maxCoeff(),
                0.0);
      EXPECT_EQ((direct.Damping().Evaluate(theta) - reused.Damping().Evaluate(theta))
                    .cwiseAbs()
                    .maxCoeff(),
                0.0);
    }
  }
  NcvOperatingPoint other;
  other.equilibrium = Eigen::VectorXd::Constant(chain.num_coordinates(), 1e-3);
  EXPECT_THROW(AssembleNcvPeriodicTerms(series, other), InputError);
}

// Tiny and zero bends: f = O(β²) sits near its own round-off, so a purely relative tail test
// never converges (it used to double to 4096 samples and report kTailAboveTolerance). With the
// absolute floor (NcvFourierOptions::absolute_tolerance) the series converges at once and
// matches the small-angle law of one joint, whose neglected terms are O(β³) in g and O(β²) in H
// (below 1e-11 for β ≤ 1e-6 rad):
//   f = (β²/4) sin 2θ,   g(v'_in, w'_in, v'_out, w'_out) = (β/2)(−sin 2θ, cos 2θ − 1, sin 2θ,
//   −cos 2θ − 1),   g(τ_0) = 1 + f_θ,   g(τ_1) = 1,   H_slopes = JointHessianAtZero(θ).
TEST(NcvPeriodicTerms, TinyAndZeroMisalignmentConvergeWithFewSamples) {
  for (double beta : {1e-6, 1e-9, 0.0}) {
    NcvChain chain;
    chain.joints = {{beta, 0.0, 0.0}};
    const NcvKinematicSeries series = ComputeNcvKinematicSeries(chain, {});
    std::printf("[ achieved ] beta = %.0e: %s\n", beta, series.message.c_str());
    ASSERT_EQ(series.status, NcvTermsStatus::kConverged) << series.message;
    EXPECT_LE(series.num_samples, 64) << series.message;
    const int i0 = SlopeIndex(0, JointSide::kInput, SlopePlane::kV);
    double worst_f = 0.0, worst_g = 0.0, worst_h = 0.0;
    for (int j = 0; j < 11; ++j) {
      const double theta = 0.05 + kPi * j / 11.0;
      const double s2 = std::sin(2 * theta), c2 = std::cos(2 * theta);
      worst_f = std::max(
          worst_f, std::abs(series.deviation.Evaluate(theta)(0, 0) - 0.25 * beta * beta * s2));
      Eigen::VectorXd g_ref(6);
      g_ref << 1.0 + 0.5 * beta * beta * c2, -0.5 * beta * s2, 0.5 * beta * (c2 - 1.0),
          0.5 * beta * s2, -0.5 * beta * (c2 + 1.0), 1.0;
      worst_g = std::max(worst_g, (series.gradient.Evaluate(theta) - g_ref).cwiseAbs().maxCoeff());
      const Eigen::MatrixXd h = series.hessian.Evaluate(theta);
      worst_h = std::max(worst_h,
                         (h.block(i0, i0, 4, 4) - JointHessianAtZero(theta)).cwiseAbs().maxCoeff());
    }
    Report("tiny bend: f vs (beta^2/4) sin 2theta (abs)", worst_f);
    Report("tiny bend: g vs small-angle law (abs)", worst_g);
    Report("tiny bend: H slopes vs closed form (abs)", worst_h);
    EXPECT_LT(worst_f, 1e-15);
    EXPECT_LT(worst_g, 1e-14);
    EXPECT_LT(worst_h, 1e-11);
  }
  // The thesis's Ch. 3 chain (ψ = 0°, 90°, 0°; A: δ, C: −δ) at a tiny offset, wound up.
  NcvChain offset;
  offset.joints = {{1e-6, 0.0, 0.0}, {0.0, 0.0, 90.0 * kDeg}, {-1e-6, 0.0, 0.0}};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(offset.num_coordinates());
  q[TwistIndex(1)] = q[TwistIndex(2)] = -0.45;
  const NcvKinematicSeries wound = ComputeNcvKinematicSeries(offset, q);
  std::printf("[ achieved ] Ch. 3 chain at 1e-6 rad, wound up: %s\n", wound.message.c_str());
  EXPECT_EQ(wound.status, NcvTermsStatus::kConverged) << wound.message;
  EXPECT_LE(wound.num_samples, 64);
  // Without the floor (the former purely relative test) the same bend does not converge.
  NcvFourierOptions relative_only;
  relative_only.absolute_tolerance = 0.0;
  relative_only.max_samples = 128;
  NcvChain tiny;
  tiny.joints = {{1e-6, 0.0, 0.0}};
  EXPECT_EQ(ComputeNcvKinematicSeries(tiny, {}, relative_only).status,
            NcvTermsStatus::kTailAboveTolerance);
}

TEST(NcvPeriodicTerms, RejectsInvalidInput) {
  NcvChain chain = Ah64Chain(1.0 * kDeg, 0.0);
  NcvOperatingPoint op;
  op.shaft_speed_rad_s = -1.0;
  EXPECT_THROW(ComputeNcvPeriodicTerms(chain, op), InputError);
  op.shaft_speed_rad_s = 10.0;
  op.equilibrium = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(ComputeNcvPeriodicTerms(chain, op), InputError);
  op.equilibrium.resize(0);
  NcvFourierOptions options;
  options.min_samples = 12;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("min_samples"), std::string::npos);
  EXPECT_THROW(ComputeNcvPeriodicTerms(chain, op, options), InputError);
  options = NcvFourierOptions{};
  options.absolute_tolerance = -1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("absolute_tolerance"), std::string::npos);
}

}  // namespace
}  // namespace design::coupling
