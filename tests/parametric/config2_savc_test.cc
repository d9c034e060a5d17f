// SAVC on the Configuration II H∞ loop (thesis Ch. 5.3, 5.5–5.6). Every number is checked
// against something the code under test did not produce:
//  - the LFT form of the 1× maps (one r × r solve per δT) against a dense solve of the loop at
//    the same δT, and the nominal maps against the open-loop formula (I − G K)⁻¹ G with G and
//    K evaluated separately (no closed-loop assembly);
//  - the update against Configuration I's real-stacked MHAVC update (robust::AvcUpdate) on the
//    real form of the same complex map; Λ at δT = 0 against its closed form w/(σ² + w);
//    ρ(Λ) < 1 / > 1 against the iterated update converging to Eq. 5.20's U_AVC / diverging;
//  - every δT_conv by ρ just inside and just outside, on the LFT and on the directly perturbed
//    model (FE rebuilt at δT), whose closed loop is stable there;
//  - the control path's zeros against the plant's zeros and the controller's poles (Eigen),
//    and the critical speeds by the conditioning of T̂ there.

#include "design/parametric/config2_savc.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>

#include "config2_model_fixture.h"
#include "design/hinf/zeros.h"
#include "design/parametric/config2_hinf.h"
#include "design/parametric/evaluators.h"
#include "design/robust/harmonic_response.h"
#include "design/study/amb_input.h"

namespace design::parametric {
namespace {

using cd = std::complex<double>;
constexpr double kRpm = 2 * M_PI / 60;
constexpr double kDesignSpeed = 4815 * kRpm;
constexpr double kSolveTolerance = 1e-9;  // relative, two dense solves of a 40-state loop

using testing::Model;
using testing::Src;

const hinf::StateSpace& Controller() {
  static const hinf::StateSpace k = [] {
    const Config2HinfDesign d = DesignConfig2Hinf(Model(), kDesignSpeed);
    EXPECT_TRUE(d.synthesis.ok());
    return d.controller_si;
  }();
  return k;
}

double RelDiff(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// The real form of a complex-linear map on [Re; Im].
Eigen::MatrixXd RealForm(const Eigen::MatrixXcd& t) {
  const Eigen::Index r = t.rows(), c = t.cols();
  Eigen::MatrixXd m(2 * r, 2 * c);
  m << t.real(), -t.imag(), t.imag(), t.real();
  return m;
}
Eigen::VectorXd RealForm(const Eigen::VectorXcd& v) {
  Eigen::VectorXd m(2 * v.size());
  m << v.real(), v.imag();
  return m;
}

TEST(Config2Savc, LftMapsMatchTheDirectSolveAndTheOpenLoopFormula) {
  const Config2TemperatureModel& m = Model();
  const hinf::StateSpace& k = Controller();
  double worst_lft = 0, worst_open = 0;
  for (double rpm : {600.0, 2400.0, 4815.0, 6000.0}) {
    const Config2Plant p = m.PlantAt(rpm * kRpm);
    const Eigen::VectorXcd f = Config2ImbalanceForce(m, {}, p.speed_rad_s);
    const Config2SynchronousLoop loop = Config2SynchronousLoopAt(p, k, f);
    for (double dT : {-100.0, 37.0, 250.0}) {
      const Config2SynchronousResponse a = loop.At(dT);
      const Config2SynchronousResponse b =
          Config2DirectSynchronousResponse(p, p.LftStateMatrix(dT), k, f);
      for (double e : {RelDiff(a.T_yu, b.T_yu), RelDiff(a.T_iu, b.T_iu), RelDiff(a.Y_d, b.Y_d),
                       RelDiff(a.I_d, b.I_d)}) {
        EXPECT_LT(e, kSolveTolerance) << rpm << " RPM, dT " << dT;
        worst_lft = std::max(worst_lft, e);
      }
    }
    // Open loop: G(iΩ) = C_y (iΩ − A0)⁻¹ [B_u, B_d], K(iΩ) from the controller alone; u = K y +
    // u_s.
    const int n = p.num_states();
    Eigen::MatrixXcd s = -p.A0.cast<cd>();
    s.diagonal().array() += cd(0, p.speed_rad_s);
    Eigen::MatrixXcd bd = Eigen::MatrixXcd::Zero(n, 1);
    bd.bottomRows(n / 2) = f;
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(s);
    const Eigen::MatrixXcd g = p.C_y.cast<cd>() * lu.solve(p.B_u.cast<cd>());
    const Eigen::VectorXcd gd = p.C_y.cast<cd>() * lu.solve(bd);
    const Eigen::MatrixXcd kk = hinf::FrequencyResponse(k, p.speed_rad_s);
    const Eigen::MatrixXcd sens = (Eigen::MatrixXcd::Identity(6, 6) - g * kk).inverse();
    const Eigen::MatrixXcd tyu = sens * g;
    const Eigen::VectorXcd yd = sens * gd;
    for (double e : {RelDiff(loop.nominal.T_yu, tyu), RelDiff(loop.nominal.Y_d, yd),
                     RelDiff(loop.nominal.T_iu, Eigen::MatrixXcd::Identity(6, 6) + kk * tyu),
                     RelDiff(loop.nominal.I_d, kk * yd)}) {
      EXPECT_LT(e, 1e-7) << rpm << " RPM";  // (I − GK)⁻¹ is the worse-conditioned route
      worst_open = std::max(worst_open, e);
    }
  }
  std::cout << "[ achieved ] LFT vs dense solve " << worst_lft << ", vs open-loop formula "
            << worst_open << "\n";
}

TEST(Config2Savc, ImbalanceForceIsThePointForceOnTheModes) {
  // The 1 mm patch against the point force on the shape functions: at a node of the mesh
  // (the interior node nearest 2.0 m) the consistent load is the node's DOF rows; Φᵀ of that.
  const Config2TemperatureModel& m = Model();
  Config2Imbalance u;
  {
    double best = 1e9;
    for (const model::Node& n : m.fe_model().nodes()) {
      if (std::abs(n.x_m - 2.0) < std::abs(best - 2.0)) best = n.x_m;
    }
    u.at.x_m = best;
  }
  u.magnitude_kg_m = 1e-3;
  u.phase_rad = 0.3;
  const double w = 300.0;
  const Eigen::VectorXcd f = Config2ImbalanceForce(m, u, w);
  const model::RotorModel& fe = m.fe_model();
  const int node = fe.FindNode(u.at);
  const cd v = u.magnitude_kg_m * w * w * std::exp(cd(0, u.phase_rad));
  const Eigen::VectorXcd ref =
      m.basis().transpose().cast<cd>() *
      (fe.DofRow(node, model::Dof::kLateralY).transpose().cast<cd>() * v +
       fe.DofRow(node, model::Dof::kLateralZ).transpose().cast<cd>() * (cd(0, -1) * v));
  // The patch's error is O(patch²) of the shape functions' curvature (the slope term of the
  // Hermite functions cancels between the patch's halves).
  EXPECT_LT(RelDiff(f, ref), 1e-5);
  std::cout << "[ achieved ] patch vs nodal point force " << RelDiff(f, ref) << "\n";
}

TEST(Config2Savc, UpdateIsTheRealStackedMhavcUpdateAndTheRadiusPredictsIteration) {
  const Config2TemperatureModel& m = Model();
  const hinf::StateSpace& k = Controller();
  const Config2Plant p = m.PlantAt(kDesignSpeed);
  const Eigen::VectorXcd f = Config2ImbalanceForce(m, {}, p.speed_rad_s);
  const Config2SynchronousLoop loop = Config2SynchronousLoopAt(p, k, f);
  const Eigen::MatrixXcd& th = loop.nominal.T_yu;

  for (double w : {0.0, 1e-9, 1e-7}) {
    // One update against Configuration I's MHAVC code on the real form.
    const Eigen::VectorXcd u = Eigen::VectorXcd::Random(6) * 0.1;
    const Eigen::VectorXcd y = th * u + loop.nominal.Y_d;
    const Eigen::VectorXcd next = SavcUpdate(th, w, u, y);
    const Eigen::VectorXd ref =
        robust::AvcUpdate(RealForm(th), robust::AvcWeights{1.0, w}, RealForm(u), RealForm(y));
    EXPECT_LT((RealForm(next) - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff(), 1e-10);

    // Λ at δT = ±50 degF against the real-stacked MHAVC update applied to the unit inputs:
    // with Y_FB = 0, U_{i+1} = Λ U_i, so the columns of Λ (real form) are AvcUpdate(e_k).
    for (double dT : {-50.0, 50.0}) {
      const Eigen::MatrixXcd t = loop.At(dT).T_yu;
      const Eigen::MatrixXd tr = RealForm(t), thr = RealForm(th);
      Eigen::MatrixXd lambda(12, 12);
      for (int c = 0; c < 12; ++c) {
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(12, c);
        lambda.col(c) = robust::AvcUpdate(thr, robust::AvcWeights{1.0, w}, e, tr * e);
      }
      const double stacked =
          Eigen::EigenSolver<Eigen::MatrixXd>(lambda).eigenvalues().cwiseAbs().maxCoeff();
      const double rho = AnalyzeSavc(loop.At(dT), th, w).spectral_radius;
      EXPECT_NEAR(rho, stacked, 1e-9 * std::max(stacked, 1e-12)) << "w " << w << ", dT " << dT;
    }
    // At δT = 0 the estimate is exact: Λ = 0 for every w_eff (one update converges).
    EXPECT_EQ(AnalyzeSavc(loop.nominal, th, w).spectral_radius, 0.0);
  }

  // ρ < 1 ⇔ the iterated update on the actual (perturbed) loop converges to Eq. 5.20's U_AVC,
  // ρ > 1 ⇔ it diverges; a w_eff and δT of each kind, found by the margin search itself.
  Config2SavcOptions o;
  o.effort_weights_m2_A2 = {0.0};
  o.direct_checks = false;
  const Config2SavcPoint pt = EvaluateConfig2Savc(m, kDesignSpeed, k, o);
  ASSERT_TRUE(pt.nominal_stable);
  const double margin = pt.margins[0].conv_degF;
  ASSERT_TRUE(std::isfinite(margin)) << "no loss of convergence to test divergence with";
  const double sign = pt.margins[0].hot_degF <= pt.margins[0].cold_degF ? 1.0 : -1.0;
  for (double factor : {0.9, 1.1}) {
    const Config2SynchronousResponse a = loop.At(sign * factor * margin);
    const SavcSteadyState s = AnalyzeSavc(a, th, 0.0);
    Eigen::VectorXcd u = Eigen::VectorXcd::Zero(6);
    for (int i = 0; i < 400; ++i) u = SavcUpdate(th, 0.0, u, a.T_yu * u + a.Y_d);
    const double gap = (u - s.U_c).norm() / s.U_c.norm();
    std::cout << "[ achieved ] dT = " << factor << " x margin: rho " << s.spectral_radius
              << ", |U_400 - U_AVC|/|U_AVC| " << gap << "\n";
    if (factor < 1) {
      EXPECT_LT(s.spectral_radius, 1.0);
      EXPECT_LT(gap, 1e-6 + 10 * std::pow(s.spectral_radius, 400));
    } else {
      EXPECT_GT(s.spectral_radius, 1.0);
      EXPECT_GT(gap, 1e3);
    }
  }
}

TEST(Config2Savc, EveryConvergenceMarginIsConfirmedInsideAndOutside) {
  const Config2TemperatureModel& m = Model();
  const hinf::StateSpace& k = Controller();
  Config2SavcOptions o;
  o.effort_weights_m2_A2 = {0.0, 1e-8, 1e-7};
  for (double rpm : {1500.0, 4815.0}) {
    const Config2SavcPoint pt = EvaluateConfig2Savc(m, rpm * kRpm, k, o);
    ASSERT_TRUE(pt.nominal_stable);
    EXPECT_TRUE(pt.confirmed) << rpm << " RPM";
    for (const SavcConvergenceMargin& g : pt.margins) {
      std::cout << "[ achieved ] " << rpm << " RPM, w_eff " << g.effort_weight_m2_A2
                << ": dT_conv +" << g.hot_degF << " / -" << g.cold_degF << " degF (direct +"
                << g.direct_hot_degF << " / -" << g.direct_cold_degF << "), dT_stab "
                << pt.stability_bound_degF << ", dT_max " << g.max_degF << "\n";
      EXPECT_EQ(g.max_degF, std::min(pt.stability_bound_degF, g.conv_degF));
      for (auto [margin, in, out] :
           {std::tuple{g.hot_degF, g.hot_inside_rho, g.hot_outside_rho},
            {g.cold_degF, g.cold_inside_rho, g.cold_outside_rho},
            {g.direct_hot_degF, g.direct_hot_inside_rho, g.direct_hot_outside_rho},
            {g.direct_cold_degF, g.direct_cold_inside_rho, g.direct_cold_outside_rho}}) {
        if (!std::isfinite(margin)) continue;
        EXPECT_LT(in, 1.0);
        EXPECT_GE(out, 1.0);
      }
      if (std::isfinite(g.direct_hot_degF)) {
        EXPECT_LT(g.direct_hot_abscissa, 0.0);
      }
      if (std::isfinite(g.direct_cold_degF)) {
        EXPECT_LT(g.direct_cold_abscissa, 0.0);
      }
      // The direct model's margin differs from the LFT's by the law's δT² term only.
      if (std::isfinite(g.hot_degF) && std::isfinite(g.direct_hot_degF)) {
        EXPECT_NEAR(g.direct_hot_degF, g.hot_degF, 0.05 * g.hot_degF);
      }
      // No crossing stepped over: ρ on a grid 10× finer than the scan stays below 1.
      const Config2Plant p = m.PlantAt(rpm * kRpm);
      const Config2SynchronousLoop loop =
          Config2SynchronousLoopAt(p, k, Config2ImbalanceForce(m, {}, p.speed_rad_s));
      for (double sign : {1.0, -1.0}) {
        const double margin = sign > 0 ? g.hot_degF : g.cold_degF;
        const double end = std::min(margin, 300.0);
        for (double d = 0.1; d < (1 - 1e-3) * end; d += 0.1) {
          ASSERT_LT(AnalyzeSavc(loop.At(sign * d), loop.nominal.T_yu, g.effort_weight_m2_A2)
                        .spectral_radius,
                    1.0)
              << rpm << " RPM, dT " << sign * d;
        }
      }
    }
  }
}

TEST(Config2Savc, WorstCaseIndicesBoundTheNominalAndTheDirectModel) {
  const Config2TemperatureModel& m = Model();
  const hinf::StateSpace& k = Controller();
  Config2SavcOptions o;
  o.effort_weights_m2_A2 = {1e-7};
  o.direct_checks = false;
  o.performance_bound_degF = 0.0;
  const Config2SavcPoint nominal = EvaluateConfig2Savc(m, 3000 * kRpm, k, o);
  EXPECT_DOUBLE_EQ(nominal.worst_fb_rms_vibration_m, nominal.fb_rms_vibration_m);
  EXPECT_DOUBLE_EQ(nominal.worst_fbavc_rms_vibration_m[0], nominal.savc_rms_vibration_m[0]);
  o.performance_bound_degF = 50.0;
  const Config2SavcPoint band = EvaluateConfig2Savc(m, 3000 * kRpm, k, o);
  EXPECT_GE(band.worst_fb_rms_vibration_m, band.fb_rms_vibration_m);
  // The directly perturbed model at the band's ends lies under the LFT's sup, up to the law's
  // δT² term (3.4e-3 of the change at 100 degF).
  const Config2Plant p = m.PlantAt(3000 * kRpm);
  const Eigen::VectorXcd f = Config2ImbalanceForce(m, {}, p.speed_rad_s);
  for (double dT : {-50.0, 50.0}) {
    const Config2SynchronousResponse d =
        Config2DirectSynchronousResponse(p, m.DirectStateMatrix(p.speed_rad_s, dT), k, f);
    EXPECT_LE(RmsOverAxes(d.Y_d), band.worst_fb_rms_vibration_m * (1 + 1e-2));
  }
  std::cout << "[ achieved ] 3000 RPM: J_FB nominal " << nominal.fb_rms_vibration_m * 1e6
            << " um, over |dT| <= 50: " << band.worst_fb_rms_vibration_m * 1e6 << " um; J_FBAVC "
            << band.worst_fbavc_rms_vibration_m[0] * 1e6 << " um\n";
}

TEST(Config2Savc, ControlPathZerosAreThePlantZerosAndTheControllerPoles) {
  const Config2TemperatureModel& m = Model();
  const hinf::StateSpace& k = Controller();
  const Config2Plant p = m.PlantAt(kDesignSpeed);
  const std::vector<cd> zeros = Config2ControlPathZeros(p, k);
  hinf::StateSpace g{p.A0, p.B_u, p.C_y, Eigen::MatrixXd::Zero(6, 6)};
  const hinf::ZerosResult gz = hinf::TransmissionZeros(g);
  ASSERT_TRUE(gz.ok);
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::MatrixXd>(k.A).eigenvalues();
  EXPECT_EQ(zeros.size(), gz.zeros.size() + static_cast<std::size_t>(poles.size()));
  auto nearest = [&](cd z) {
    double d = 1e300;
    for (cd c : zeros) d = std::min(d, std::abs(c - z));
    return d / std::max(1.0, std::abs(z));
  };
  double worst = 0;
  for (cd z : gz.zeros) worst = std::max(worst, nearest(z));
  for (Eigen::Index j = 0; j < poles.size(); ++j) worst = std::max(worst, nearest(poles(j)));
  EXPECT_LT(worst, 1e-6);
  std::cout << "[ achieved ] control-path zeros vs plant zeros + controller poles: " << worst
            << "\n";

  const auto speeds = TransmissionZeroCriticalSpeeds(m, k, kDesignSpeed, 6000 * kRpm);
  for (const TransmissionZeroSpeed& s : speeds) {
    // A fixed point: the zero of the loop at Ω_c sits at iΩ_c (up to its damping).
    const auto zc = Config2ControlPathZeros(m.PlantAt(s.speed_rad_s), k);
    double best = 1e300;
    for (cd z : zc) best = std::min(best, std::abs(std::abs(z.imag()) - s.speed_rad_s));
    EXPECT_LT(best, 1e-6 * s.speed_rad_s);
    // The SAVC's authority (σ_min/σ_max of T̂) dips there against ±10 % of the speed.
    auto conditioning = [&](double w) {
      const Config2Plant pw = m.PlantAt(w);
      const Eigen::VectorXd sv =
          Eigen::JacobiSVD<Eigen::MatrixXcd>(
              Config2SynchronousLoopAt(pw, k, Config2ImbalanceForce(m, {}, w)).nominal.T_yu)
              .singularValues();
      return sv(sv.size() - 1) / sv(0);
    };
    double to_pole = 1e300;
    for (Eigen::Index j = 0; j < poles.size(); ++j) {
      to_pole = std::min(to_pole, std::abs(poles(j) - s.zero) / std::abs(s.zero));
    }
    std::cout << "[ achieved ] zero " << s.zero << ": relative distance to the nearest "
              << "controller pole " << to_pole << "\n";
    const double at = conditioning(s.speed_rad_s);
    std::cout << "[ achieved ] transmission-zero critical speed " << s.speed_rad_s / kRpm
              << " RPM (zeta " << s.damping_ratio << "): cond " << at << " vs "
              << conditioning(0.9 * s.speed_rad_s) << " / " << conditioning(1.1 * s.speed_rad_s)
              << "\n";
    // An (almost) undamped zero makes T̂ (almost) singular at Ω_c: the SAVC's authority there
    // is a thousandth of its value 2 % away.
    if (std::abs(s.damping_ratio) < 1e-3) {
      EXPECT_LT(at, 1e-3 * std::min(conditioning(0.98 * s.speed_rad_s),
                                    conditioning(1.02 * s.speed_rad_s)));
    }
  }
}

TEST(Config2SavcEvaluators, ReportTheLibraryAtTheSettingsSpeedAndTheDesignsWeight) {
  // Plumbing: the evaluators equal the library called directly (the numbers are validated
  // above), w_eff is the design's AVC effort, the band the settings' temperature axis.
  const Config2TemperatureModel& m = Model();
  Design d;
  d.driveline = m.driveline();
  d.avc.effort = 1e-8;
  EvaluatorSettings s;
  s.speed_rad_s = kDesignSpeed;
  s.temperature_deviations_K = {-50 * kKelvinPerDegF, 0.0, 50 * kKelvinPerDegF};
  const EvaluatorRegistry r = BuiltinEvaluators();
  auto value = [&](const char* name) {
    const EvaluatorValue v = r.Get(name).evaluate(d, s);
    EXPECT_TRUE(v.ok) << name << ": " << v.message;
    return v.value;
  };
  Config2SavcOptions o;
  o.effort_weights_m2_A2 = {1e-8};
  o.performance_bound_degF = 50.0;
  const Config2SavcPoint pt = EvaluateConfig2Savc(m, kDesignSpeed, Controller(), o);
  EXPECT_EQ(value("savc_convergence_margin_degF"), pt.margins[0].conv_degF);
  EXPECT_EQ(value("savc_temperature_margin_degF"), pt.margins[0].max_degF);
  EXPECT_EQ(value("savc_worst_fb_rms_vibration_m"), pt.worst_fb_rms_vibration_m);
  EXPECT_EQ(value("savc_worst_fbavc_rms_vibration_m"), pt.worst_fbavc_rms_vibration_m[0]);
  // The peak current: the library's, and (an invariant) at least the RMS over the 6 axes at
  // δT = 0, which the band includes, and at most √6 times the largest RMS over the band's
  // responses it was taken from.
  const double peak = value("savc_worst_fbavc_peak_current_A");
  EXPECT_EQ(peak, pt.worst_fbavc_peak_current_A[0]);
  EXPECT_GE(peak, pt.savc_rms_current_A[0]);
  EXPECT_GT(peak, 0.0);
  {
    const Config2Plant p = m.PlantAt(kDesignSpeed);
    const Config2SynchronousLoop loop =
        Config2SynchronousLoopAt(p, Controller(), Config2ImbalanceForce(m, {}, p.speed_rad_s));
    double worst_rms = 0.0;
    for (int j = -40; j <= 40; ++j) {  // the band's 41 points a side (the options' default)
      worst_rms = std::max(
          worst_rms, AnalyzeSavc(loop.At(50.0 * j / 40), loop.nominal.T_yu, 1e-8).rms_current_A);
    }
    EXPECT_LE(peak, std::sqrt(6.0) * worst_rms * (1 + 1e-12));
    std::cout << "[ achieved ] peak SAVC current " << peak << " A (RMS over axes at dT = 0 "
              << pt.savc_rms_current_A[0] << " A, worst over the band " << worst_rms << " A)\n";
  }
  const auto speeds =
      TransmissionZeroCriticalSpeeds(m, Controller(), kDesignSpeed, 2 * kDesignSpeed);
  double nearest = kDesignSpeed;
  for (const auto& c : speeds) nearest = std::min(nearest, std::abs(c.speed_rad_s - kDesignSpeed));
  EXPECT_EQ(value("transmission_zero_speed_distance_rad_s"), nearest);
  std::cout << "[ achieved ] at 4815 RPM, w_eff 1e-8: dT_conv " << pt.margins[0].conv_degF
            << " degF, nearest zero speed " << nearest / kRpm << " RPM away\n";
  // Through a workspace keyed by the design (a design problem's evaluator) the evaluators share
  // one model and one synthesis per design: the same values; a new design key recomputes.
  GridWorkspace ws;
  ws.design = {1.0};
  for (const char* name :
       {"hinf_gamma_per_degF", "savc_temperature_margin_degF",
        "transmission_zero_speed_distance_rad_s", "savc_worst_fbavc_rms_vibration_m"}) {
    const EvaluatorInfo& e = r.Get(name);
    EXPECT_EQ(e.Evaluate(d, s, &ws).value, value(name)) << name;
  }
  Design other = d;
  other.driveline.ambs[1].at.x_m += 0.3;
  ws.design = {2.0};
  EXPECT_EQ(r.Get("transmission_zero_speed_distance_rad_s").Evaluate(other, s, &ws).value,
            r.Get("transmission_zero_speed_distance_rad_s").evaluate(other, s).value);
  // No speed: refused with the reason.
  s.speed_rad_s = 0;
  const EvaluatorValue none = r.Get("savc_temperature_margin_degF").evaluate(d, s);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.message.find("speed"), std::string::npos) << none.message;
}

TEST(Config2SavcEvaluators, TheHinfWeightsAreDesignVariablesOfTheSynthesis) {
  // The design layer's default weights are the synthesis defaults (the shipped results), a
  // variable moves the design's weight, the evaluators synthesise with it (the library called
  // directly with those options), and γ follows the theorem: for every controller the norm of
  // [q; ε_u u] does not fall as ε_u grows, so neither does its infimum (to the bisection's
  // relative tolerance).
  const hinf::HinfSynthesisOptions defaults = Config2SynthesisDefaults();
  EXPECT_EQ(HinfWeights{}.control, defaults.control_weight);
  EXPECT_EQ(HinfWeights{}.measurement_noise, defaults.measurement_noise_weight);
  const Config2TemperatureModel& m = Model();
  Design base;
  base.driveline = m.driveline();
  const std::vector<DesignVariable> vars = {
      {"eps_u", VariableKind::kHinfControlWeight, "", {}, 1e-5, 1.0, optimize::Scaling::kLog},
      {"eps_w", VariableKind::kHinfNoiseWeight, "", {}, 1e-5, 1.0, optimize::Scaling::kLog}};
  CheckVariables(base, vars);
  EvaluatorSettings s;
  s.speed_rad_s = kDesignSpeed;
  const EvaluatorRegistry r = BuiltinEvaluators();
  double previous = 0;
  for (double eps_u : {1e-4, 1e-2, 1e-1}) {
    const Design d = ApplyDesign(base, vars, {eps_u, 1e-4});
    EXPECT_EQ(d.hinf.control, eps_u);
    EXPECT_EQ(d.hinf.measurement_noise, 1e-4);
    Config2HinfOptions o;
    o.synthesis.control_weight = eps_u;
    const Config2HinfDesign direct = DesignConfig2Hinf(m, kDesignSpeed, o);
    ASSERT_TRUE(direct.synthesis.ok()) << direct.synthesis.message;
    const EvaluatorValue gamma = r.Get("hinf_gamma_per_degF").evaluate(d, s);
    ASSERT_TRUE(gamma.ok) << gamma.message;
    EXPECT_EQ(gamma.value, direct.synthesis.gamma);
    EXPECT_EQ(r.Get("hinf_temperature_margin_degF").evaluate(d, s).value,
              direct.margins.stability_bound_degF);
    EXPECT_GE(gamma.value, previous * (1 - 2 * defaults.relative_tolerance)) << eps_u;
    std::cout << "[ achieved ] eps_u " << eps_u << ": gamma " << gamma.value << " 1/degF, dT_stab "
              << direct.margins.stability_bound_degF << " degF\n";
    previous = gamma.value;
  }
  // A weight belongs to the whole design: a target, or a bound that is not positive, is refused.
  std::vector<DesignVariable> bad = vars;
  bad[0].target = "AMB1";
  EXPECT_THROW(CheckVariables(base, bad), InputError);
  bad = vars;
  bad[1].lower = 0;
  EXPECT_THROW(CheckVariables(base, bad), InputError);
}

TEST(Config2SavcEvaluators, TheMarginOverARunUpEnvelopeIsTheSmallestPerSpeed) {
  // savc_min_temperature_margin_degF: the design speed's controller at every speed of the
  // settings' envelope and at the transmission-zero critical speeds inside it. At the design
  // speed alone it is savc_temperature_margin_degF (which also runs the direct checks); over
  // 5000/5500 RPM (no zero speed between) the smaller of the library's per-speed δT_max; over
  // 2000–5500 RPM, which holds the Table 5.1 design's zero speeds (the undamped 3212 and 4797
  // RPM among them), the smallest over the grid and those speeds, no more than over the grid
  // alone; without speeds it fails with the reason.
  const Config2TemperatureModel& m = Model();
  Design d;
  d.driveline = m.driveline();
  d.avc.effort = 6e-8;
  EvaluatorSettings s;
  s.speed_rad_s = kDesignSpeed;
  const EvaluatorRegistry r = BuiltinEvaluators();
  const EvaluatorInfo& e = r.Get("savc_min_temperature_margin_degF");
  const EvaluatorValue none = e.evaluate(d, s);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.message.find("savc_speeds_rad_s"), std::string::npos) << none.message;
  s.savc_speeds_rad_s = {kDesignSpeed};
  const EvaluatorValue at_design = e.evaluate(d, s);
  ASSERT_TRUE(at_design.ok) << at_design.message;
  EXPECT_EQ(at_design.value, r.Get("savc_temperature_margin_degF").evaluate(d, s).value);
  Config2SavcOptions o;
  o.effort_weights_m2_A2 = {6e-8};
  o.direct_checks = false;
  auto margin = [&](double w) {
    return EvaluateConfig2Savc(m, w, Controller(), o).margins[0].max_degF;
  };
  s.savc_speeds_rad_s = {5000 * kRpm, 5500 * kRpm};
  const EvaluatorValue high = e.evaluate(d, s);
  ASSERT_TRUE(high.ok) << high.message;
  EXPECT_EQ(high.value, std::min(margin(5000 * kRpm), margin(5500 * kRpm)));
  s.savc_speeds_rad_s = {2000 * kRpm, kDesignSpeed, 5500 * kRpm};
  const auto zeros = TransmissionZeroCriticalSpeeds(m, Controller(), kDesignSpeed, 5500 * kRpm);
  double smallest = std::min({margin(2000 * kRpm), margin(kDesignSpeed), margin(5500 * kRpm)});
  const double grid_only = smallest;
  int undamped = 0;
  for (const auto& z : zeros) {
    if (z.speed_rad_s < 2000 * kRpm) continue;
    smallest = std::min(smallest, margin(z.speed_rad_s));
    for (double rpm : {3212.0, 4797.0}) undamped += std::abs(z.speed_rad_s / kRpm - rpm) < 1.0;
  }
  EXPECT_EQ(undamped, 2);
  const EvaluatorValue envelope = e.evaluate(d, s);
  ASSERT_TRUE(envelope.ok) << envelope.message;
  EXPECT_EQ(envelope.value, smallest);
  EXPECT_LE(envelope.value, grid_only);
  std::cout << "[ achieved ] w_eff 6e-8: dT_max " << at_design.value << " degF at 4815 RPM, "
            << high.value << " degF over 5000/5500 RPM, " << envelope.value
            << " degF over 2000-5500 RPM with its zero speeds (" << envelope.message << ")\n";
}

TEST(Config2Savc, AmbPlacementMovesTheTransmissionZeroSpeeds) {
  // Fig. 5.5: AMB1/AMB3 moved from 0.2/0.8 Ls to 0.3/0.7 Ls, each layout with its own H∞
  // design. The undamped zero speeds of each are fixed points (checked by recomputing the
  // zeros there) where the open-loop plant G(iΩ) itself is singular (σ_min/σ_max, no
  // controller, no AB08ND), and they move by more than 100 RPM.
  auto undamped = [](const Config2TemperatureModel& m) {
    const Config2HinfDesign d = DesignConfig2Hinf(m, kDesignSpeed);
    EXPECT_TRUE(d.synthesis.ok());
    std::vector<double> out;
    for (const auto& c :
         TransmissionZeroCriticalSpeeds(m, d.controller_si, kDesignSpeed, 6000 * kRpm)) {
      if (std::abs(c.damping_ratio) > 1e-6) continue;
      const Config2Plant p = m.PlantAt(c.speed_rad_s);
      Eigen::MatrixXcd s = -p.A0.cast<cd>();
      s.diagonal().array() += cd(0, c.speed_rad_s);
      const Eigen::MatrixXcd g = p.C_y.cast<cd>() * s.partialPivLu().solve(p.B_u.cast<cd>());
      const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues();
      EXPECT_LT(sv(sv.size() - 1) / sv(0), 1e-8) << c.speed_rad_s / kRpm << " RPM";
      out.push_back(c.speed_rad_s / kRpm);
    }
    return out;
  };
  const std::vector<double> nominal = undamped(Model());
  const study::StudyInput in =
      study::StudyInput::Load(Src("studies/drivelines/fmc_config2_ambs_0p3_0p5_0p7.toml"));
  const study::AmbDrivelineInput d = study::ReadAmbDriveline(in.Root().Subtable("driveline"));
  const std::vector<double> moved = undamped(Config2TemperatureModel(d.driveline.baseline));
  ASSERT_EQ(nominal.size(), 2u);
  ASSERT_EQ(moved.size(), 2u);
  std::cout << "[ achieved ] undamped zero speeds [RPM]: AMBs at 0.2/0.5/0.8 Ls " << nominal[0]
            << ", " << nominal[1] << "; at 0.3/0.5/0.7 Ls " << moved[0] << ", " << moved[1] << "\n";
  for (int k = 0; k < 2; ++k) EXPECT_GT(std::abs(moved[k] - nominal[k]), 100.0);
}

TEST(Config2Savc, SmallestEffortWeightHoldsTheMarginByTheMarginSearch) {
  // At the undamped zero speed near the design speed (w_eff = 0 has no margin there), the
  // bisection's threshold for 100 degF against EvaluateConfig2Savc's scan-and-bisection per
  // side (a different path): δT_max ≥ 100 at w_eff*, < 100 at w_eff*/1.02.
  const Config2TemperatureModel& m = Model();
  const hinf::StateSpace& k = Controller();
  const auto speeds = TransmissionZeroCriticalSpeeds(m, k, kDesignSpeed, 6000 * kRpm);
  double omega = 0;
  for (const auto& c : speeds) {
    if (std::abs(c.damping_ratio) < 1e-6 && c.speed_rad_s > omega) omega = c.speed_rad_s;
  }
  ASSERT_GT(omega, 0);
  const auto loops = Config2SynchronousLoops(m, k, {omega}, {});
  const EffortWeightThreshold t = SmallestConvergentEffortWeight(loops, 100.0, 1.0, 0.0, 1e-6);
  ASSERT_TRUE(t.found);
  EXPECT_LE(t.weight / t.failing, 1.01 + 1e-12);
  Config2SavcOptions o;
  o.effort_weights_m2_A2 = {t.weight, t.weight / 1.02};
  o.direct_checks = false;
  o.max_deviation_degF = 101.0;
  const Config2SavcPoint pt = EvaluateConfig2Savc(m, omega, k, o);
  std::cout << "[ achieved ] at " << omega / kRpm << " RPM w_eff* = " << t.weight
            << " m^2/A^2: dT_max " << pt.margins[0].max_degF << " degF; at w_eff*/1.02 "
            << pt.margins[1].max_degF << " degF\n";
  EXPECT_GE(pt.margins[0].max_degF, 100.0);
  EXPECT_LT(pt.margins[1].max_degF, 100.0);
  EXPECT_THROW(SmallestConvergentEffortWeight(loops, 100.0, 1.0, 0.0, t.failing), InputError);
}

TEST(Config2Savc, BadOptionsAreRefusedByName) {
  std::string e;
  Config2SavcOptions o;
  o.effort_weights_m2_A2 = {-1.0};
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("effort_weights_m2_A2"), std::string::npos);
  o = {};
  o.scan_step_degF = 0;
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("scan_step_degF"), std::string::npos);
  o = {};
  o.performance_points = 1;
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("performance_points"), std::string::npos);
  EXPECT_THROW(SavcConvergenceMatrix(Eigen::MatrixXcd::Zero(2, 2), Eigen::MatrixXcd::Zero(2, 2), 0),
               InputError);
}

}  // namespace
}  // namespace design::parametric
