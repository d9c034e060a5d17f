// Configuration II (thesis Ch. 5): the temperature LFT of the shipped FMC driveline and the H∞
// design on it. Every number is checked against something the code under test did not produce:
//  - A_T (central difference of FE models rebuilt by StructureAt) against the closed form of
//    the material law applied to the nominal modal matrices (Eq. 5.6 with δc + δk on the
//    damping terms, since C = ξ(T) K(T));
//  - the LFT against the directly perturbed model at several δT: the residual is exactly the
//    δT² term of the law (closed form δc δk), so the LFT's error is known;
//  - B_p C_q = A_T, and the balanced factorisation (‖B_p e‖ = ‖C_qᵀ e‖ per channel);
//  - ‖G_qp‖∞ by AB13DD against Hamiltonian bisection; γ ≥ ‖G_qp‖ of the loop as given;
//  - every margin by the spectral abscissa of the directly perturbed closed loop just inside
//    (stable) and just outside (unstable), and 1/‖G_qp‖ ≤ the exact margins (small gain).

#include "design/parametric/config2_hinf.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>

#include "config2_model_fixture.h"
#include "design/parametric/evaluators.h"
#include "design/study/amb_input.h"

namespace design::parametric {
namespace {

constexpr double kRpm = 2 * M_PI / 60;
constexpr double kDesignSpeed = 4815 * kRpm;
// Table 5.2 per °F.
constexpr double kDeltaK = -0.0625e-2, kDeltaC = 0.125e-2;

constexpr double kDifferenceTolerance = 1e-8;  // relative to ‖A_T‖ (rounding of the FE builds)
constexpr double kLawTolerance = 1e-8;         // relative to ‖δT A_T‖

using testing::Model;
using testing::Src;

TEST(Config2Plant, TwentyStatesOfTenLateralModesAndSixAmbAxes) {
  const Config2TemperatureModel& m = Model();
  const Config2Plant p = m.PlantAt(kDesignSpeed);
  EXPECT_EQ(p.num_states(), 20);
  EXPECT_EQ(p.num_axes(), 6);
  EXPECT_EQ(p.C_y.rows(), 6);
  // Mass-normalised (Eq. 5.4: M = I).
  EXPECT_LT((m.nominal().mass - Eigen::MatrixXd::Identity(10, 10)).cwiseAbs().maxCoeff(), 1e-9);
  std::cout << "[ achieved ] modal frequencies [Hz]:";
  for (int k = 0; k < 10; ++k) std::cout << " " << m.modal_frequencies_rad_s()(k) / (2 * M_PI);
  std::cout << "\n[ achieved ] skipped (axial/torsion) [Hz]:";
  for (double f : m.skipped_frequencies_rad_s()) std::cout << " " << f / (2 * M_PI);
  std::cout << "\n";
  // y/z pairs of a symmetric shaft.
  for (int k = 0; k < 10; k += 2) {
    EXPECT_NEAR(m.modal_frequencies_rad_s()(k + 1) / m.modal_frequencies_rad_s()(k), 1, 1e-6);
  }
}

TEST(Config2Plant, TemperatureMatrixIsTheMaterialLawOnTheNominalModalMatrices) {
  const Config2TemperatureModel& m = Model();
  for (double rpm : {0.0, 2400.0, 4815.0, 6000.0}) {
    SCOPED_TRACE(rpm);
    const Config2Plant p = m.PlantAt(rpm * kRpm);
    const Config2ModalMatrices& n = m.nominal();
    // Closed form: K ∝ E → δk; C = ξK and K_rd ∝ ξE → δc + δk (first order).
    const Eigen::MatrixXd expected = ThesisEq56TemperatureMatrix(
        n.stiffness, n.damping, n.rotating_damping, rpm * kRpm, kDeltaK, kDeltaC + kDeltaK);
    const double err = (p.A_T - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff();
    std::cout << "[ achieved ] " << rpm << " RPM: A_T vs closed form, worst entry " << err
              << " of max|A_T|\n";
    EXPECT_LT(err, kDifferenceTolerance);
    // The thesis's Eq. 5.4 form (δc alone on C and K_rd) differs by δk on those blocks.
    const Eigen::MatrixXd thesis = ThesisEq56TemperatureMatrix(
        n.stiffness, n.damping, n.rotating_damping, rpm * kRpm, kDeltaK, kDeltaC);
    const Eigen::MatrixXd damping_blocks = ThesisEq56TemperatureMatrix(
        Eigen::MatrixXd::Zero(10, 10), n.damping, n.rotating_damping, rpm * kRpm, 0.0, 1.0);
    EXPECT_NEAR((thesis - p.A_T).norm() / (std::abs(kDeltaK) * damping_blocks.norm()), 1, 1e-6);
    // Factorisation: B_p C_q = A_T, balanced (equal column/row norms per channel).
    EXPECT_LT((p.B_p * p.C_q - p.A_T).cwiseAbs().maxCoeff(), 1e-12 * p.A_T.cwiseAbs().maxCoeff());
    for (int j = 0; j < p.B_p.cols(); ++j) {
      EXPECT_NEAR(p.B_p.col(j).norm() / p.C_q.row(j).norm(), 1, 1e-10);
    }
    EXPECT_LE(p.B_p.cols(), 10);  // A_T = [0 0; X Y] has rank ≤ N
  }
}

TEST(Config2Plant, LftMatchesTheDirectlyPerturbedModelUpToTheQuadraticTermOfTheLaw) {
  const Config2TemperatureModel& m = Model();
  const Config2Plant p = m.PlantAt(kDesignSpeed);
  const Config2ModalMatrices& n = m.nominal();
  // The δT² term in closed form: (1 + δc δT)(1 + δk δT) on C and Ω K_rd.
  const Eigen::MatrixXd att =
      ThesisEq56TemperatureMatrix(Eigen::MatrixXd::Zero(10, 10), n.damping, n.rotating_damping,
                                  kDesignSpeed, 0.0, kDeltaC * kDeltaK);
  EXPECT_LT((p.A_TT - att).cwiseAbs().maxCoeff(), 1e-4 * att.cwiseAbs().maxCoeff());
  for (double dT : {-100.0, -37.0, 25.0, 100.0}) {
    SCOPED_TRACE(dT);
    const Eigen::MatrixXd direct = m.DirectStateMatrix(kDesignSpeed, dT);
    const Eigen::MatrixXd residual = direct - p.LftStateMatrix(dT);
    const double law =
        (residual - dT * dT * att).cwiseAbs().maxCoeff() / (dT * p.A_T).cwiseAbs().maxCoeff();
    const double lin = residual.cwiseAbs().maxCoeff() / (dT * p.A_T).cwiseAbs().maxCoeff();
    std::cout << "[ achieved ] dT = " << dT << " degF: LFT error " << lin
              << " of the temperature change (the quadratic term); after it " << law << "\n";
    EXPECT_LT(law, kLawTolerance);
  }
}

TEST(Config2Hinf, DesignAtTheDesignSpeedIsCertifiedAndItsMarginsConfirmed) {
  const Config2TemperatureModel& m = Model();
  const Config2HinfDesign d = DesignConfig2Hinf(m, kDesignSpeed);
  std::cout << "[ achieved ] " << d.synthesis.BriefReport() << "\n[ achieved ] "
            << d.margins.message
            << "\n[ achieved ] gamma at eps/10: " << d.synthesis.gamma_at_tenth_weights << "\n";
  std::cout << "[ achieved ] cheap lower bound " << d.synthesis.cheap_lower_bound
            << ", gamma_lower " << d.synthesis.gamma_lower << ", eps_u "
            << d.synthesis.control_weight_used << ", eps_w "
            << d.synthesis.measurement_noise_weight_used << ", A_T sv "
            << d.plant.temperature_singular_values.transpose() << "\n";
  std::cout << "[ achieved ] lft: " << d.margins.lft.message << "\n";
  ASSERT_TRUE(d.synthesis.ok()) << d.synthesis.message;
  const Config2Margins& g = d.margins;
  ASSERT_TRUE(g.nominal_stable);
  // The loop formed here (SI controller) is the loop hinf::LowerLft formed of the scaled plant.
  const Eigen::MatrixXd acl = Config2ClosedLoopMatrix(d.plant, d.plant.A0, d.controller_si);
  EXPECT_LT((acl - d.synthesis.closed_loop.A).cwiseAbs().maxCoeff(),
            1e-9 * acl.cwiseAbs().maxCoeff());
  // Two norm methods.
  EXPECT_NEAR(g.gqp_norm / g.gqp_norm_check, 1, 1e-6);
  // γ of the regularised plant bounds the loop of the plant as given.
  EXPECT_LE(g.gqp_norm, d.synthesis.gamma * (1 + 1e-9));
  // RealParameterMargin's own factorisation and norm give the same bound.
  EXPECT_NEAR(g.lft.small_gain_bound * g.gqp_norm, 1, 1e-6);
  // Another factorisation, another (still sufficient) bound.
  std::cout << "[ achieved ] structural-factorisation bound "
            << g.structural_factorisation_bound_degF << " degF\n";
  EXPECT_LE(g.structural_factorisation_bound_degF, g.lft.upper_margin);
  EXPECT_LE(g.structural_factorisation_bound_degF, g.lft.lower_margin);
  // Small gain: the bound is below both exact margins, and inside it the directly perturbed
  // loop is stable.
  EXPECT_LE(g.stability_bound_degF, g.lft.upper_margin);
  EXPECT_LE(g.stability_bound_degF, g.lft.lower_margin);
  EXPECT_LT(g.bound_inside_lft_abscissa_hot, 0);
  EXPECT_LT(g.bound_inside_lft_abscissa_cold, 0);
  // The direct loop where the law holds (NaN beyond it: δT < −800 °F).
  auto stable_or_outside = [&](double abscissa, double dT) {
    if (dT > g.law_lower_degF && dT < g.law_upper_degF) {
      EXPECT_LT(abscissa, 0) << "dT = " << dT;
    } else {
      EXPECT_TRUE(std::isnan(abscissa)) << "dT = " << dT;
    }
  };
  stable_or_outside(g.bound_inside_abscissa_hot, g.stability_bound_degF);
  stable_or_outside(g.bound_inside_abscissa_cold, -g.stability_bound_degF);
  // The regularising weights move γ little (γ at ε/10 is the closer upper bound of the
  // singular problem).
  EXPECT_LE(d.synthesis.gamma_at_tenth_weights, d.synthesis.gamma * (1 + 2e-3));
  EXPECT_GT(d.synthesis.gamma_at_tenth_weights, 0.99 * d.synthesis.gamma);
  // The LFT and the directly perturbed loop lose stability at nearly the same δT (the law's
  // quadratic term is 3e-3 of the linear one at 100 °F, ~3e-2 at 1000 °F).
  if (std::isfinite(g.direct_upper_margin_degF)) {
    EXPECT_NEAR(g.direct_upper_margin_degF / g.lft.upper_margin, 1, 0.05);
  }
  // The LFT's exact margins, confirmed by RealParameterMargin's own checks.
  if (std::isfinite(g.lft.upper_margin)) {
    EXPECT_LT(g.lft.upper_inside_abscissa, 0);
    EXPECT_GE(g.lft.upper_outside_abscissa, 0);
  }
  // The direct loop's margins: stable just inside, unstable just outside.
  if (std::isfinite(g.direct_upper_margin_degF)) {
    EXPECT_LT(g.direct_upper_inside_abscissa, 0);
    EXPECT_GE(g.direct_upper_outside_abscissa, 0);
  }
  if (std::isfinite(g.direct_lower_margin_degF)) {
    EXPECT_LT(g.direct_lower_inside_abscissa, 0);
    EXPECT_GE(g.direct_lower_outside_abscissa, 0);
  }
  EXPECT_TRUE(g.confirmed) << g.message;
}

}  // namespace
}  // namespace design::parametric

namespace design::parametric {
namespace {

// The design-layer evaluators are the library's design at the settings' speed.
TEST(Config2HinfEvaluators, ReportTheDesignOfTheLibrary) {
  const Config2TemperatureModel& m = Model();
  Design d;
  d.driveline = m.driveline();
  EvaluatorSettings s;
  s.speed_rad_s = kDesignSpeed;
  const EvaluatorRegistry r = BuiltinEvaluators();
  const EvaluatorValue gamma = r.Get("hinf_gamma_per_degF").evaluate(d, s);
  const EvaluatorValue bound = r.Get("hinf_temperature_margin_degF").evaluate(d, s);
  const EvaluatorValue exact = r.Get("hinf_exact_temperature_margin_degF").evaluate(d, s);
  ASSERT_TRUE(gamma.ok && bound.ok && exact.ok) << gamma.message << bound.message << exact.message;
  const Config2HinfDesign h = DesignConfig2Hinf(m, kDesignSpeed);
  EXPECT_EQ(gamma.value, h.synthesis.gamma);
  EXPECT_EQ(bound.value, h.margins.stability_bound_degF);
  EXPECT_EQ(exact.value, std::min(h.margins.lft.upper_margin, h.margins.lft.lower_margin));
  // Small gain.
  EXPECT_LE(bound.value, exact.value);
  EXPECT_LE(1.0 / gamma.value, bound.value * (1 + 1e-9));
  // A driveline without a temperature law has no LFT: refused with the reason.
  Design cold = d;
  for (auto& mat : cold.driveline.materials) mat.sensitivity = {};
  const EvaluatorValue none = r.Get("hinf_temperature_margin_degF").evaluate(cold, s);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.message.find("temperature law"), std::string::npos) << none.message;
}

}  // namespace
}  // namespace design::parametric
