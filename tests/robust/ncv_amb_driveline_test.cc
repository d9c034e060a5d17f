// Configuration I (thesis Ch. 4): the AMB–NCV driveline model, its Floquet closed loop and the
// robust stability machinery, against independent references.

#include "design/robust/ncv_amb_driveline.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <set>

#include "design/control/closed_loop_modes.h"
#include "design/control/levitation.h"
#include "design/core/units.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"

namespace design::robust {
namespace {

using units::kDegToRad;
using units::kPi;
using units::kRpmToRadPerS;

const NcvAmbDriveline& Driveline() {
  static const NcvAmbDriveline d(study::ConfigurationOneSpec());
  return d;
}

control::AmbFeedback ThesisFeedback(const NcvAmbDriveline& d) {
  return control::UniformFeedback(d.ambs(), control::AxisControllerOptions{});
}

// Torsion on the load inertia: the two tubes in series, fixed at the drive, J_L at the load end,
// with a third of the tubes' polar inertia (Rayleigh's correction): ω² = k/(J_L + J_s/3).
TEST(NcvAmbDriveline, TorsionModeMatchesTheLoadInertiaClosedForm) {
  const NcvAmbDriveline& d = Driveline();
  const double ro = 0.1143 / 2, ri = ro - 1.651e-3;
  const double jp = 0.5 * kPi * (std::pow(ro, 4) - std::pow(ri, 4));
  const double k = 27e9 * jp / 6.67;
  const double js = 2800 * jp * 6.67;
  const double f_ref = std::sqrt(k / (12.5 + js / 3)) / (2 * kPi);
  EXPECT_NEAR(d.shaft_torsional_stiffness()[1], 2 * k, 1e-9 * k);
  ASSERT_TRUE(d.torsion_modes()[0]);
  EXPECT_NEAR(d.basis_frequencies_rad_s()[0] / (2 * kPi), f_ref, 1e-4 * f_ref);
  const std::vector<NominalMode> modes = NominalModalSummary(d, ThesisFeedback(d));
  ASSERT_FALSE(modes.empty());
  const auto it = std::find_if(modes.begin(), modes.end(),
                               [](const NominalMode& m) { return m.kind == "torsion"; });
  ASSERT_NE(it, modes.end());
  EXPECT_NEAR(it->frequency_hz, f_ref, 1e-4 * f_ref);
  EXPECT_NEAR(it->damping_ratio, 0.002, 2e-4);  // ζ_φ plus the small ξK part
}

// The first axial mode of the driveline: the two tubes in series (the middle coupling carries
// axial force), axial motion held at the drive end only, with the three 0.645 kg AMB rotors of
// Table 4.2 on the tube. Independent reference: the transfer matrix of a continuous rod
// (u, N = EA u') through the uniform pieces and the point masses, fixed-free, whose first root
// of N(L) = 0 is found by bisection. The mode is classified axial, not bending (the radial AMBs
// do not see it), and its damping ratio is the structural xi omega / 2 (C = xi K with the
// loss factor 0.002 matched at 50 Hz).
TEST(NcvAmbDriveline, FirstAxialModeIsTheRodWithTheAmbRotorsAndIsNotBending) {
  const NcvAmbDriveline& d = Driveline();
  const double ro = 0.1143 / 2, ri = ro - 1.651e-3, L = 6.67;
  const double ea = 75e9 * kPi * (ro * ro - ri * ri), c = std::sqrt(75e9 / 2800.0);
  const std::vector<std::pair<double, double>> masses = {
      {1.33, 0.645}, {3.67, 0.645}, {5.34, 0.645}};
  auto end_force = [&](double w) {
    const double k = w / c;
    double u = 0, n = 1, x = 0;
    auto advance = [&](double to) {
      const double l = to - x, un = u * std::cos(k * l) + n / (ea * k) * std::sin(k * l);
      n = -ea * k * u * std::sin(k * l) + n * std::cos(k * l);
      u = un;
      x = to;
    };
    for (const auto& [at, m] : masses) {
      advance(at);
      n -= m * w * w * u;
    }
    advance(L);
    return n;
  };
  double lo = 2 * kPi * 100, hi = 2 * kPi * 190;  // one root: f_rod = c / 4L = 194 Hz, masses lower
  ASSERT_LT(end_force(lo) * end_force(hi), 0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (end_force(lo) * end_force(mid) <= 0 ? hi : lo) = mid;
  }
  const double f_ref = 0.5 * (lo + hi) / (2 * kPi);

  std::vector<double> axial_hz;
  for (int i = 0; i < d.num_modes(); ++i) {
    if (d.basis_mode_kinds()[i] == model::ModeKind::kAxial) {
      axial_hz.push_back(d.basis_frequencies_rad_s()[i] / (2 * kPi));
    }
  }
  ASSERT_FALSE(axial_hz.empty());
  // Linear axial elements: relative error ~ (k h)^2 / 24 ~ 2e-4 at this mesh.
  EXPECT_NEAR(axial_hz.front(), f_ref, 1e-3 * f_ref);

  const std::vector<NominalMode> modes = NominalModalSummary(d, ThesisFeedback(d));
  bool axial = false;
  for (const NominalMode& m : modes) {
    if (std::abs(m.frequency_hz - axial_hz.front()) > 1e-3 * f_ref) continue;
    EXPECT_EQ(m.kind, "axial");
    EXPECT_NEAR(m.damping_ratio, 0.002 * m.frequency_hz / (2 * 50.0), 1e-6);
    axial = true;
  }
  EXPECT_TRUE(axial);
  // The least-damped bending mode is a bending mode, not the rod mode's 0.00356.
  for (const NominalMode& m : modes) {
    if (m.kind == "bending") {
      EXPECT_GT(std::abs(m.frequency_hz - f_ref), 0.01 * f_ref);
    }
  }
}

// The levitation limit of the Configuration I loop must be where the static stiffness turns
// singular.
TEST(NcvAmbDriveline, LevitationLimitIsWhereStaticStiffnessTurnsSingular) {
  const NcvAmbDriveline& d = Driveline();
  const control::LevitationLimit lev =
      control::FindLevitationLimit(d.NominalPlant(0.0).stiffness, d.ambs());
  ASSERT_EQ(lev.status, control::LevitationLimit::Status::kFound) << lev.message;
  const Eigen::MatrixXd ks =
      control::StaticStiffness(d.NominalPlant(0.0).stiffness, d.ambs(), lev.kp_A_m);
  const Eigen::VectorXcd ev = ks.eigenvalues();
  double smallest = 1e300, largest = 0;
  for (int i = 0; i < ev.size(); ++i) {
    smallest = std::min(smallest, std::abs(ev[i]));
    largest = std::max(largest, std::abs(ev[i]));
  }
  EXPECT_LT(smallest, 1e-8 * largest);
}

// Converged values of the levitation limit. (a) Collocated sensors: K_shaft is positive
// semi-definite and k_p acts on the actuator-plane displacement, so the limit is at most the
// rigid-rotor value k_x/k_i (the shaft's own stiffness helps). (b) The Table 4.2 sensor offset
// (25.4 mm) makes the static stiffness non-symmetric and the bound no longer holds; there the
// plain modal basis converges with the number of modes to the statically corrected basis's value
// (the truncated modes' static flexibility at the AMBs is what it misses): 4587 A/m with 20
// modes, 5019 with 80, 5023 statically corrected.
TEST(NcvAmbDriveline, LevitationLimitConvergesToTheStaticallyCorrectedValue) {
  constexpr double kTol = 2e-3;  // relative; 80 plain modes are measured 7.6e-4 below
  auto limit = [](bool static_correction, int modes, double sensor_offset_m) {
    NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
    spec.static_correction = static_correction;
    spec.num_modes = modes;
    for (AmbSite& site : spec.ambs) site.amb.sensor_offset_m = sensor_offset_m;
    const NcvAmbDriveline d(spec);
    return control::FindLevitationLimit(d.NominalPlant(0.0).stiffness, d.ambs()).kp_A_m;
  };
  const control::AmbLinearization lin =
      control::LinearizeAmb(study::ConfigurationOneSpec().ambs[0].amb);
  const double rigid = lin.position_stiffness_N_m / lin.current_gain_N_A;
  const double collocated = limit(true, 20, 0.0);
  EXPECT_LE(collocated, rigid * (1 + 1e-9));
  const double corrected = limit(true, 20, 25.4e-3);
  const double plain80 = limit(false, 80, 25.4e-3);
  const double plain20 = limit(false, 20, 25.4e-3);
  EXPECT_NEAR(plain80 / corrected, 1.0, kTol);
  EXPECT_LT(plain20, plain80);  // truncation: converges from below here
  std::printf(
      "[ worst ] levitation limit: collocated %.1f <= k_x/k_i = %.1f; offset 25.4 mm: plain 20 "
      "modes %.1f, plain 80 %.1f, statically corrected %.1f A/m (80 vs corrected %.1e)\n",
      collocated, rigid, plain20, plain80, corrected, std::abs(plain80 / corrected - 1.0));
}

// Zero misalignment and torque: the periodic closed loop is constant and Floquet's exponent is
// the spectral abscissa of the nominal LTI closed loop assembled directly.
TEST(NcvAmbDriveline, AlignedWithoutTorqueReducesToTheLtiEigenvalueTest) {
  const NcvAmbDriveline& d = Driveline();
  const control::AmbFeedback fb = ThesisFeedback(d);
  for (double rpm : {0.0, 2000.0, 4815.0}) {
    DrivelineOperatingPoint p;
    p.speed_rad_s = rpm * kRpmToRadPerS;
    const DrivelinePeriodicPlant plant = d.Plant(p, d.Kinematics(p));
    const floquet::PeriodicSystem sys = ClosedLoopSystem(plant, fb);
    EXPECT_TRUE(sys.A.IsConstant() && sys.E->IsConstant()) << rpm;
    StabilityWorkspace ws;
    const PointStability s = EvaluatePointStability(plant, fb, {}, &ws);
    const double lti =
        control::SpectralAbscissa(control::AssembleClosedLoop(d.NominalPlant(p.speed_rad_s), fb));
    EXPECT_NEAR(s.max_real_exponent_per_s, lti, 1e-6 * std::abs(lti)) << rpm;
    EXPECT_FALSE(s.periodic);
  }
}

// E(t) x' = A(t) x integrated by classical RK4 written here (E solved at every stage), on both
// sides of the levitation boundary of the robust region (k_p = 3000 A/m below it, the thesis's
// 15000 above it) at a strongly periodic point (4815 RPM, 2500 N·m, 8°): the simulated
// monodromy's spectral radius agrees with the Floquet engine's, and a long simulation started
// on the dominant Floquet eigenvector grows (or decays) at the engine's max Re λ.
TEST(NcvAmbDriveline, FloquetAgreesWithTimeDomainSimulationOnBothSidesOfTheBoundary) {
  const NcvAmbDriveline& d = Driveline();
  DrivelineOperatingPoint p;
  p.speed_rad_s = 4815 * kRpmToRadPerS;
  p.load_torque_N_m = 2500;
  p.misalignment_v_rad = 8 * kDegToRad;
  const DrivelinePeriodicPlant plant = d.Plant(p, d.Kinematics(p));
  for (double kp : {3000.0, 15000.0}) {
    SCOPED_TRACE(kp);
    control::AxisControllerOptions c;
    c.pid.kp_A_m = kp;
    const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), c);
    const floquet::PeriodicSystem sys = ClosedLoopSystem(plant, fb);
    ASSERT_FALSE(sys.A.IsConstant());
    const floquet::FloquetResult fr = floquet::AnalyzeFloquet(sys);
    ASSERT_EQ(fr.status, floquet::FloquetStatus::kConverged) << fr.message;
    EXPECT_EQ(fr.verdict, kp < 4000 ? floquet::Verdict::kUnstable : floquet::Verdict::kStable);

    const int n = sys.num_states();
    const double t_period = sys.period_s;
    const double w = 2 * kPi / t_period;
    Eigen::MatrixXd e(n, n), a(n, n);
    auto rhs = [&](double t, const Eigen::MatrixXd& x) -> Eigen::MatrixXd {
      sys.E->EvaluateAtPhase(w * t, e);
      sys.A.EvaluateAtPhase(w * t, a);
      return e.partialPivLu().solve(a * x);
    };
    sys.E->EvaluateAtPhase(0.0, e);
    sys.A.EvaluateAtPhase(0.0, a);
    const double rho = (e.partialPivLu().solve(a)).eigenvalues().cwiseAbs().maxCoeff();
    const int steps = static_cast<int>(std::ceil(t_period * rho / 0.5));
    const double h = t_period / steps;
    auto integrate = [&](Eigen::MatrixXd x, int periods) {
      for (int s = 0; s < steps * periods; ++s) {
        const double t = (s % steps) * h;
        const Eigen::MatrixXd k1 = rhs(t, x);
        const Eigen::MatrixXd k2 = rhs(t + 0.5 * h, x + 0.5 * h * k1);
        const Eigen::MatrixXd k3 = rhs(t + 0.5 * h, x + 0.5 * h * k2);
        const Eigen::MatrixXd k4 = rhs(t + h, x + h * k3);
        x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      return x;
    };
    const Eigen::MatrixXd phi = integrate(Eigen::MatrixXd::Identity(n, n), 1);
    Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(phi);
    int dom = 0;
    const double rho_sim = es.eigenvalues().cwiseAbs().maxCoeff(&dom);
    EXPECT_NEAR(rho_sim, fr.spectral_radius, 1e-6 * fr.spectral_radius);

    // Long simulation from the dominant eigenvector (real and imaginary parts together).
    const Eigen::VectorXcd v = es.eigenvectors().col(dom);
    Eigen::MatrixXd x0(n, 2);
    x0.col(0) = v.real();
    x0.col(1) = v.imag();
    const int periods = 20;
    const Eigen::MatrixXd xk = integrate(x0, periods);
    const double rate = std::log(xk.norm() / x0.norm()) / (periods * t_period);
    EXPECT_NEAR(rate, fr.max_real_exponent_per_s, 1e-3 * std::abs(fr.max_real_exponent_per_s));
    EXPECT_EQ(rate > 0, fr.max_real_exponent_per_s > 0);
  }
}

// The low-speed, large-misalignment points that dominate a robust box (T_b ||P|| = 171 at
// 1000 RPM and 8 deg: the load inertia's NCV coupling): the default (kAutomatic) picks the
// Gauss-Magnus step; it and ETDRK4 must both match the adaptive DOPRI 5(4) reference on every
// watched multiplier at the sweeps' tolerance, Magnus in fewer steps.
TEST(NcvAmbDriveline, LargePeriodicPartPointsAgreeWithTheAdaptiveReference) {
  constexpr double kTol = 1e-6;
  const NcvAmbDriveline& d = Driveline();
  DrivelineOperatingPoint p;
  p.speed_rad_s = 1000 * kRpmToRadPerS;
  p.load_torque_N_m = 2500;
  p.misalignment_v_rad = 8 * kDegToRad;
  const floquet::PreparedSystem sys(
      ClosedLoopSystem(d.Plant(p, d.Kinematics(p)), ThesisFeedback(d)));
  ASSERT_GE(sys.periodic_part_norm_bound() * sys.base_period_s(), 100.0);
  floquet::FloquetWorkspace ws(sys);
  floquet::FloquetOptions ref_o;
  ref_o.method = floquet::Method::kDormandPrince54;
  ref_o.associate_nominal_modes = false;
  const floquet::FloquetResult ref = floquet::AnalyzeFloquet(sys, ref_o, &ws);
  ASSERT_EQ(ref.status, floquet::FloquetStatus::kConverged) << ref.message;
  int steps[2] = {0, 0};
  int k = 0;
  for (floquet::Method method : {floquet::Method::kExponentialRK4, floquet::Method::kAutomatic}) {
    floquet::FloquetOptions o;
    o.method = method;
    o.multiplier_tolerance = kTol;
    o.associate_nominal_modes = false;
    const floquet::FloquetResult r = floquet::AnalyzeFloquet(sys, o, &ws);
    ASSERT_EQ(r.status, floquet::FloquetStatus::kConverged) << r.message;
    const double worst = floquet::MaxMultiplierDistance(ref, r, o.watch_radius);
    EXPECT_LT(worst, kTol) << floquet::MethodName(r.method);
    EXPECT_EQ(r.verdict, ref.verdict);
    steps[k++] = r.steps;
    std::printf("[ worst ] 1000 RPM, 8 deg: %s %d steps, max |mu - mu_ref| = %.2e (est. %.1e)\n",
                floquet::MethodName(r.method), r.steps, worst, r.estimated_multiplier_error);
    if (method == floquet::Method::kAutomatic) {
      EXPECT_EQ(r.method, floquet::Method::kMagnus4);
    }
  }
  EXPECT_LT(steps[1], steps[0]);
}

TEST(NcvAmbDriveline, OperatingBoxWeightsIntegrateToOneAndIndexCountsStablePoints) {
  OperatingBox box = DefaultBox(5, 3, 4);
  double sum = 0;
  for (std::size_t i = 0; i < box.size(); ++i) sum += box.Weight(i);
  EXPECT_NEAR(sum, 1.0, 1e-12);
  box.speeds_rad_s = {0, 1, 3};  // non-uniform: trapezoid weights 1/6, 1/2, 1/3
  EXPECT_NEAR(box.Weight(0) / box.Weight(1), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(box.Weight(2) / box.Weight(1), 2.0 / 3.0, 1e-12);
  std::string error;
  box.torques_N_m = {1, 0};
  EXPECT_FALSE(box.IsValid(&error));
  EXPECT_NE(error.find("torques_N_m"), std::string::npos);
}

// Temperature (Eq. 5.3 linear law): the torsion modes are pure torsion at zero misalignment, so
// their ω² scale exactly by 1 + s_t ΔT, whatever the bending sensitivity does.
TEST(NcvAmbDriveline, TemperatureScalesTheTorsionStiffnessByItsSensitivity) {
  NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;
  spec.bending_stiffness_per_K = -0.0625e-2 * 1.8;  // FMC Table 5.x values, per K
  spec.torsion_stiffness_per_K = -2.0e-5 * 1.8;
  spec.damping_per_K = 0.0;
  const NcvAmbDriveline d(spec);
  auto torsion_w2 = [&](double dt) {
    DrivelineOperatingPoint p;
    p.temperature_deviation_K = dt;
    const DrivelinePeriodicPlant plant = d.Plant(p, d.Kinematics(p));
    std::vector<int> idx;
    for (int i = 0; i < d.num_modes(); ++i) {
      if (d.torsion_modes()[i]) idx.push_back(i);
    }
    Eigen::MatrixXd m(idx.size(), idx.size()), k(idx.size(), idx.size());
    for (std::size_t r = 0; r < idx.size(); ++r) {
      for (std::size_t c = 0; c < idx.size(); ++c) {
        m(r, c) = plant.mass.mean()(idx[r], idx[c]);
        k(r, c) = plant.stiffness.mean()(idx[r], idx[c]);
      }
    }
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m);
    return es.eigenvalues()[0];
  };
  const double dt = 100 / 1.8;  // 100 °F
  EXPECT_NEAR(torsion_w2(dt) / torsion_w2(0), 1 + spec.torsion_stiffness_per_K * dt, 1e-9);
}

// A small box and model for the map tests (9 modes, every repeated frequency whole: fast).
struct SmallCase {
  NcvAmbDriveline driveline;
  OperatingBoxKinematics kinematics;
};

const SmallCase& Small() {
  static const SmallCase c = [] {
    NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
    spec.num_modes = 9;
    NcvAmbDriveline d(spec);
    OperatingBox box;
    box.speeds_rad_s = {0.0, 2500 * kRpmToRadPerS, 4815 * kRpmToRadPerS};
    box.torques_N_m = {0.0, 2500.0};
    box.misalignments_rad = {0.0, 8 * kDegToRad};
    OperatingBoxKinematics k = ComputeBoxKinematics(d, box);
    return SmallCase{std::move(d), std::move(k)};
  }();
  return c;
}

bool RobustFull(const SmallCase& c, double kp, double kd) {
  control::AxisControllerOptions o;
  o.pid.kp_A_m = kp;
  o.pid.kd_A_s_m = kd;
  StabilityWorkspace ws;
  const RobustStabilityResult r = EvaluateRobustStability(
      c.driveline, c.kinematics, control::UniformFeedback(c.driveline.ambs(), o), {}, &ws);
  EXPECT_TRUE(r.complete);
  return r.robustly_stable;
}

RobustStabilityResult BruteForce(const SmallCase& c, double kp, double kd,
                                 const RobustStabilityOptions& ro = {}) {
  control::AxisControllerOptions o;
  o.pid.kp_A_m = kp;
  o.pid.kd_A_s_m = kd;
  StabilityWorkspace ws;
  return EvaluateRobustStability(c.driveline, c.kinematics,
                                 control::UniformFeedback(c.driveline.ambs(), o), ro, &ws);
}

// Verdicts first (each point stops refining once its verdict is settled, then only the
// worst-point candidates are recomputed) must give exactly the brute-force S, verdict count,
// worst exponent and worst point, on designs that are robust, partly stable and unstable.
TEST(RobustStability, DecidingVerdictsFirstGivesTheBruteForceIndexAndMargin) {
  const SmallCase& c = Small();
  RobustStabilityOptions first;
  first.decide_verdicts_first = true;
  int partly = 0, recomputed_somewhere = 0;
  for (auto [kp, kd] : std::vector<std::pair<double, double>>{
           {1000, 8}, {1900, 1}, {1900, 8}, {15000, 175}, {15000, 1}}) {
    SCOPED_TRACE(::testing::Message() << "kp " << kp << " kd " << kd);
    const RobustStabilityResult brute = BruteForce(c, kp, kd);
    const RobustStabilityResult fast = BruteForce(c, kp, kd, first);
    ASSERT_TRUE(brute.complete && fast.complete);
    EXPECT_EQ(fast.index, brute.index);
    EXPECT_EQ(fast.unstable_count, brute.unstable_count);
    EXPECT_EQ(fast.worst_exponent_per_s, brute.worst_exponent_per_s);
    EXPECT_EQ(fast.worst_point, brute.worst_point);
    EXPECT_EQ(brute.recomputed, 0u);
    for (std::size_t i = 0; i < brute.exponents_per_s.size(); ++i) {
      // Same verdict everywhere; the other exponents carry the early estimates' accuracy.
      EXPECT_EQ(fast.exponents_per_s[i] < 0, brute.exponents_per_s[i] < 0) << "point " << i;
      EXPECT_NEAR(fast.exponents_per_s[i], brute.exponents_per_s[i],
                  0.1 * std::abs(brute.exponents_per_s[i]) + 1e-6);
    }
    if (brute.index > 0 && brute.index < 1) ++partly;
    if (fast.recomputed > 0) ++recomputed_somewhere;
    EXPECT_LT(fast.recomputed, brute.exponents_per_s.size());
  }
  EXPECT_GT(partly, 0);  // a design with stable and unstable points is among them
  EXPECT_GT(recomputed_somewhere, 0);
}

// The refined speed grids keep every base speed (issue 21): the merge of nearby speeds used to
// drop a base speed lying within merge_fraction (0.5 %) above the previous kept one, which thinned
// a dense grid (121 speeds over 3000-4815 RPM kept 49 of them and stepped over two instability
// zones) and dropped 2500 RPM of the shipped {0, 2500, 5000} under the Table 4.5 PID. Both
// refinements must still add points (the check is not vacuous) and stay within the base range.
TEST(RobustStability, RefinedSpeedGridsKeepEveryBaseSpeed) {
  const NcvAmbDriveline& d = Driveline();
  const control::AmbFeedback fb = ThesisFeedback(d);
  for (int n : {3, 51}) {
    SCOPED_TRACE(::testing::Message() << n << " base speeds over 0-5000 RPM");
    std::vector<double> base;
    for (int i = 0; i < n; ++i) base.push_back(5000.0 * i / (n - 1) * kRpmToRadPerS);
    const std::vector<double> combinations = RefineSpeedsAtCombinations(d, fb, base);
    // The forced resonances need speeds > 0 only for their harmonics; the grid is the same kind.
    const std::vector<double> resonances = RefineSpeedsAtResonances(d, fb, base, 4);
    for (const std::vector<double>* refined : {&combinations, &resonances}) {
      EXPECT_GT(refined->size(), base.size());
      EXPECT_TRUE(std::is_sorted(refined->begin(), refined->end()));
      EXPECT_EQ(std::adjacent_find(refined->begin(), refined->end()), refined->end());
      EXPECT_GE(refined->front(), base.front());
      EXPECT_LE(refined->back(), base.back());
      for (double w : base) {
        EXPECT_TRUE(std::binary_search(refined->begin(), refined->end(), w))
            << w / kRpmToRadPerS << " RPM dropped";
      }
    }
  }
}

// With refine_base_speeds_rad_s every design is judged over its own box, refined at its own
// combination speeds: the boxes differ between designs, and every map cell (full and verdict
// only) is the brute-force evaluation of that design over its own box.
TEST(RobustStability, MapJudgesEachDesignOverItsOwnRefinedBox) {
  const SmallCase& c = Small();
  GainMapOptions o;
  o.kp_A_m = {1900, 15000};
  o.kd_A_s_m = {8, 175};
  o.refine_base_speeds_rad_s = c.kinematics.box.speeds_rad_s;
  const GainMapResult full = ComputeGainMap(c.driveline, c.kinematics, o, {2});
  o.verdict_only = true;
  o.first_point_hint = c.kinematics.box.size() - 1;
  const GainMapResult fast = ComputeGainMap(c.driveline, c.kinematics, o, {1});
  std::set<std::vector<double>> axes;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      control::AxisControllerOptions k;
      k.pid.kp_A_m = o.kp_A_m[i];
      k.pid.kd_A_s_m = o.kd_A_s_m[j];
      const control::AmbFeedback fb = control::UniformFeedback(c.driveline.ambs(), k);
      const OperatingBoxKinematics own =
          DesignBoxKinematics(c.driveline, fb, c.kinematics, o.refine_base_speeds_rad_s);
      EXPECT_EQ(own.box.speeds_rad_s,
                RefineSpeedsAtCombinations(c.driveline, fb, c.kinematics.box.speeds_rad_s));
      axes.insert(own.box.speeds_rad_s);
      StabilityWorkspace ws;
      const RobustStabilityResult b = EvaluateRobustStability(c.driveline, own, fb, {}, &ws);
      SCOPED_TRACE(::testing::Message() << "kp " << k.pid.kp_A_m << " kd " << k.pid.kd_A_s_m);
      EXPECT_EQ(full.points_evaluated(i, j), static_cast<int>(b.evaluated));
      EXPECT_EQ(full.index(i, j), b.index);
      EXPECT_EQ(full.worst_exponent_per_s(i, j), b.worst_exponent_per_s);
      EXPECT_EQ(fast.robust(i, j), b.robustly_stable ? 1 : 0);
    }
  }
  EXPECT_GT(axes.size(), 1u);  // the designs' boxes differ, so the option matters
  // The hint maps to the same case at the nearest speed.
  const OperatingBox& from = c.kinematics.box;
  OperatingBox to = from;
  to.speeds_rad_s = {0.0, 2400 * kRpmToRadPerS, 4900 * kRpmToRadPerS, 5000 * kRpmToRadPerS};
  const std::size_t last = from.size() - 1;  // 4815 RPM in the last case
  EXPECT_EQ(CorrespondingPoint(from, last, to), from.CaseOf(last) * 4 + 2);
  EXPECT_EQ(CorrespondingPoint(from, from.size(), to), static_cast<std::size_t>(-1));
}

// The verdict-only map (early stop with a hint) must classify every design as the brute-force
// evaluation does, and give the same S and margin where it completes; so must the full map.
TEST(RobustStability, VerdictOnlyMapAgreesWithBruteForce) {
  const SmallCase& c = Small();
  GainMapOptions o;
  o.kp_A_m = {1000, 1900, 15000};  // below the levitation limit (1843 A/m), near it, nominal
  o.kd_A_s_m = {1, 8, 175};
  GainMapResult full = ComputeGainMap(c.driveline, c.kinematics, o, {2});
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const RobustStabilityResult b = BruteForce(c, o.kp_A_m[i], o.kd_A_s_m[j]);
      EXPECT_EQ(full.robust(i, j), b.robustly_stable ? 1 : 0);
      EXPECT_EQ(full.index(i, j), b.index);
      EXPECT_EQ(full.worst_exponent_per_s(i, j), b.worst_exponent_per_s);
      EXPECT_EQ(full.points_evaluated(i, j), static_cast<int>(b.evaluated));
    }
  }
  o.verdict_only = true;
  o.first_point_hint = c.kinematics.box.size() - 1;
  const GainMapResult fast = ComputeGainMap(c.driveline, c.kinematics, o, {1});
  int robust = 0, spared = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(full.robust(i, j), fast.robust(i, j)) << i << "," << j;
      EXPECT_EQ(full.robust(i, j) == 1, full.index(i, j) == 1.0);
      if (fast.robust(i, j)) {
        ++robust;
        EXPECT_EQ(fast.worst_exponent_per_s(i, j), full.worst_exponent_per_s(i, j));
      }
      spared += full.points_evaluated(i, j) - fast.points_evaluated(i, j);
    }
  }
  EXPECT_GT(robust, 0);
  EXPECT_LT(robust, 9);  // both kinds of design present, so the comparison means something
  EXPECT_GT(spared, 0);
  // Below the levitation limit the static stiffness is indefinite: no design levitates.
  EXPECT_LT(o.kp_A_m[0], full.levitation_limit_kp_A_m);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(full.robust(0, j), 0);
}

// Each traced interval's ends are robust by a full evaluation, and just outside an end that
// is not a search bound the design is not robust.
TEST(RobustStability, TracedIntervalEndsAreRobustAndBracketed) {
  const SmallCase& c = Small();
  RobustRegionOptions o;
  o.kp_A_m = {1900, 15000};  // near the levitation limit a low k_d is not robust
  o.kd_min_A_s_m = 0.5;
  o.kd_max_A_s_m = 1000;
  o.coarse_points = 7;
  o.kd_relative_tolerance = 0.05;
  const std::vector<RobustRow> rows = TraceRobustRegion(c.driveline, c.kinematics, o, {2});
  ASSERT_EQ(rows.size(), 2u);
  int ends_checked = 0;
  for (const RobustRow& row : rows) {
    for (const auto& [lo, hi] : row.kd_intervals_A_s_m) {
      EXPECT_TRUE(RobustFull(c, row.kp_A_m, lo)) << row.kp_A_m << " " << lo;
      EXPECT_TRUE(RobustFull(c, row.kp_A_m, hi)) << row.kp_A_m << " " << hi;
      if (lo > o.kd_min_A_s_m) {
        EXPECT_FALSE(RobustFull(c, row.kp_A_m, lo / (1 + o.kd_relative_tolerance)));
        ++ends_checked;
      }
      if (hi < o.kd_max_A_s_m) {
        EXPECT_FALSE(RobustFull(c, row.kp_A_m, hi * (1 + o.kd_relative_tolerance)));
        ++ends_checked;
      }
    }
  }
  EXPECT_GE(ends_checked, 1);  // the k_p = 1900 row has a lower k_d boundary
  // The same rows on one thread.
  const std::vector<RobustRow> one = TraceRobustRegion(c.driveline, c.kinematics, o, {1});
  for (std::size_t r = 0; r < rows.size(); ++r) {
    EXPECT_EQ(one[r].kd_intervals_A_s_m, rows[r].kd_intervals_A_s_m);
    EXPECT_EQ(one[r].points_evaluated, rows[r].points_evaluated);
  }
}

// The torsion floor (TorsionDecayFloor of NominalModalSummary) is an eigenvalue of the nominal
// closed loop assembled here from NominalPlant(0) (an independent eigen-solve of E⁻¹A), and for
// Configuration I it is −0.0509 1/s, 2 % from the −0.0501 both optima sit on over their boxes.
TEST(NcvAmbDriveline, TorsionFloorIsAnEigenvalueOfTheNominalLoop) {
  NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.torsion_damping_ratio = 0.002;  // as the shipped Configuration I studies
  const NcvAmbDriveline d(spec);
  const control::AmbFeedback fb =
      control::UniformFeedback(d.ambs(), control::AxisControllerOptions{});
  const double floor = TorsionDecayFloor(NominalModalSummary(d, fb));
  const control::ClosedLoop loop = control::AssembleClosedLoop(d.NominalPlant(0.0), fb);
  const Eigen::VectorXcd ev = Eigen::MatrixXd(loop.E.partialPivLu().solve(loop.A)).eigenvalues();
  double nearest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    nearest = std::min(nearest, std::abs(ev(i).real() - floor));
  }
  std::cout << "[ achieved ] torsion floor " << floor << " 1/s\n";
  EXPECT_LT(nearest, 1e-9 * std::abs(floor));
  EXPECT_NEAR(floor, -0.0509, 5e-4);
  // The Configuration I optima sit at -0.0501 over their boxes (the mode at 5000 RPM and 8 deg):
  // within 2 % of the nominal floor.
  EXPECT_TRUE(std::isinf(TorsionDecayFloor({})));
}

// The ~4085 RPM, 2500 N m, 8 deg zone of the Table 4.5 design (20 modes, zeta_phi = 0.002) is
// the principal parametric resonance of one bending mode by the 4 Omega harmonic (order 2 of the
// fundamental 2 Omega) of the NCV terms, not the sum combination of the 132.7 Hz bending and the
// 3.9 Hz torsion mode with 2 Omega. Independent references: the first instability tongue of a
// Mathieu-type equation is centred where twice the natural frequency equals the excitation
// frequency, with the multiplier locked at +1 (real) — so with only the orders >= 2 kept the peak
// of max Re lambda must sit at 2 f = 4 Omega, f the mode of the mean loop E0^-1 A0 (an eigen-solve
// independent of the Floquet code) nearest 2 Omega; a sum combination would lock Im lambda at
// the bending frequency (arg mu = -0.16 rad at 4083 RPM), and it cannot exist without the
// torsion mode, whereas holding torsion at every node leaves the point unstable.
TEST(NcvAmbDriveline, ConfigOneZoneIsAPrincipalResonanceOfTheFourOmegaHarmonic) {
  NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.torsion_damping_ratio = 0.002;  // as config1_pid.toml
  DrivelineOperatingPoint p;
  p.load_torque_N_m = 2500;
  p.misalignment_v_rad = 8 * kDegToRad;
  enum Keep { kAll, kFirstOnly, kSecondAndUp };
  auto system = [&p](const NcvAmbDriveline& d, double rpm, Keep keep) {
    p.speed_rad_s = rpm * kRpmToRadPerS;
    floquet::PeriodicSystem s =
        ClosedLoopSystem(d.Plant(p, d.Kinematics(p)),
                         control::UniformFeedback(d.ambs(), study::ConfigurationOneController()));
    for (floquet::FourierMatrix* f : {&s.A, &*s.E}) {
      auto& h = f->harmonics;
      h.erase(std::remove_if(h.begin(), h.end(),
                             [keep](const floquet::MatrixHarmonic& x) {
                               return (keep == kFirstOnly && x.order > 1) ||
                                      (keep == kSecondAndUp && x.order == 1);
                             }),
              h.end());
    }
    return s;
  };
  auto analyze = [&](const NcvAmbDriveline& d, double rpm, Keep keep) {
    floquet::FloquetOptions o;
    o.multiplier_tolerance = 1e-6;
    o.associate_nominal_modes = false;
    return floquet::AnalyzeFloquet(system(d, rpm, keep), o);
  };
  const NcvAmbDriveline d(spec);
  double peak_rpm = 0, peak = -1e300;
  for (double rpm = 3990; rpm <= 4080; rpm += 3) {
    const double x = analyze(d, rpm, kSecondAndUp).max_real_exponent_per_s;
    if (x > peak) peak = x, peak_rpm = rpm;
  }
  const floquet::PeriodicSystem mean_loop = system(d, peak_rpm, kAll);
  const Eigen::VectorXcd ev =
      Eigen::MatrixXd(mean_loop.E->mean.partialPivLu().solve(mean_loop.A.mean)).eigenvalues();
  const double two_omega_hz = peak_rpm / 30;
  double f = 0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    const double fi = ev(i).imag() / (2 * kPi);
    if (std::abs(fi - two_omega_hz) < std::abs(f - two_omega_hz)) f = fi;
  }
  std::cout << "[ achieved ] 4 Omega harmonic only: peak " << peak << " 1/s at " << peak_rpm
            << " RPM (2 Omega " << two_omega_hz << " Hz), mean-loop mode " << f << " Hz\n";
  EXPECT_GT(peak, 1.0);
  EXPECT_NEAR(two_omega_hz, f, 0.003 * f);  // 3 RPM grid: 0.07 %; a tongue is not symmetric
  const std::complex<double> mu = analyze(d, peak_rpm, kSecondAndUp).multipliers.front().multiplier;
  EXPECT_GT(mu.real(), 1.0);
  EXPECT_LT(std::abs(mu.imag()), 1e-9);
  // The 2 Omega harmonic alone does not destabilise the point.
  EXPECT_LT(analyze(d, peak_rpm, kFirstOnly).max_real_exponent_per_s, 0.0);
  // The whole system at the zone: real multiplier > 1 (a sum combination would be complex).
  const std::complex<double> mu_all = analyze(d, 4083, kAll).multipliers.front().multiplier;
  EXPECT_GT(mu_all.real(), 1.0);
  EXPECT_LT(std::abs(mu_all.imag()), 1e-9);
  // Torsion held at every node: no torsion mode in the basis, the zone stays.
  NcvAmbDrivelineSpec held = spec;
  for (int g = 0; g < static_cast<int>(held.rotor.segments.size()); ++g) {
    const model::SegmentSpec& seg = held.rotor.segments[g];
    for (int k = (g == 0 ? 1 : 0); k <= seg.num_elements; ++k)
      held.rotor.constraints.push_back(
          {{g, seg.start_m + seg.length_m * k / seg.num_elements}, {model::Dof::kTorsion}});
  }
  for (const AmbSite& a : spec.ambs)
    for (const model::Station& st : {a.at, a.SensorStation()})
      held.rotor.constraints.push_back({st, {model::Dof::kTorsion}});
  const NcvAmbDriveline h(held);
  EXPECT_EQ(std::count(h.torsion_modes().begin(), h.torsion_modes().end(), true), 0);
  EXPECT_GT(analyze(h, 4012, kAll).max_real_exponent_per_s, 1.0);
}

}  // namespace
}  // namespace design::robust
