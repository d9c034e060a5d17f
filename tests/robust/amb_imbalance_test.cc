// AMB current and force demand of the Configuration I driveline at the thesis's reference
// imbalance (Eq. 4.5), checked against independent computations:
//  - a time-domain simulation of the nominal closed loop (trapezoidal rule written here, from
//    rest) whose steady-state synchronous harmonic matches the phasor solution;
//  - the modal response against the full FE model's closed loop (placements on FE DOFs, force
//    from the FE model directly): 20 modes with static correction agree to 1e-3; plain 20 modes
//    are off by ~10 % (reported) and 41 plain modes are closer;
//  - the balance-grade conversion against ISO 21940-11's permissible residual unbalance of each
//    segment's mass (the lumped integral of the sine distribution);
//  - the sweep's bookkeeping on the real driveline (peaks are the table's maxima, limits are
//    amb.h's).

#include "design/robust/amb_imbalance.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>

#include "design/core/units.h"
#include "design/robust/amb_sites.h"
#include "design/study/configuration_one.h"

namespace design::robust {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Trapezoidal rule with Ωh = 2π/400: phase error (Ωh)²/12 ≈ 2e-5; transients decay over 3 s
// (slowest lateral mode ζω ≈ 4 1/s) and the Fourier window of 40 periods rejects the rest.
constexpr double kTimeDomainTolerance = 2e-4;  // relative, on the current and force phasors
// 20 modes with one static correction mode per AMB axis (the local deflection under each AMB
// force, which the sensor 25.4 mm away reads) against the full FE model.
constexpr double kModalVsFeTolerance = 1e-3;  // relative, on every axis's current and force
// ISO conversion: exact up to the lumped integral's quadrature.
constexpr double kGradeTolerance = 1e-9;  // relative

control::AxisControllerOptions Table45() {
  control::AxisControllerOptions c;
  c.pid.kp_A_m = 15000;
  c.pid.kd_A_s_m = 175;
  c.pid.ki_A_m_s = 1000;
  return c;
}

NcvAmbDrivelineSpec Spec(int modes) {
  NcvAmbDrivelineSpec s = study::ConfigurationOneSpec();
  s.num_modes = modes;
  s.torsion_damping_ratio = 0.002;
  return s;
}

double RelativeError(const std::vector<cd>& a, const std::vector<cd>& b) {
  double num = 0, den = 0;
  for (std::size_t j = 0; j < a.size(); ++j) {
    num = std::max(num, std::abs(a[j] - b[j]));
    den = std::max(den, std::abs(b[j]));
  }
  return num / den;
}

TEST(AmbImbalance, PhasorMatchesTheSteadyStateOfATimeDomainSimulation) {
  const NcvAmbDriveline d(Spec(20));
  const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), Table45());
  const analysis::SynchronousExcitation exc = ReferenceExcitation(d.fe_model(), {});
  const double w = 3000 * units::kRpmToRadPerS;
  const control::SecondOrderPlant plant = d.NominalPlant(w);
  const Eigen::VectorXcd f = ModalSynchronousForce(d, exc, w);
  const control::AxisPhasors phasor = control::SynchronousAxisResponse(plant, fb, f, w);

  // E ẋ = A x + b(t), b = B_d Re(F e^{iΩt}), from x = 0.
  const control::ClosedLoop loop = control::AssembleClosedLoop(plant, fb);
  const int n = plant.num_dofs(), nx = loop.layout.num_states();
  const int per_period = 400, periods = static_cast<int>(std::ceil(3.0 * w / (2 * kPi)));
  const int window = 40;
  const double h = 2 * kPi / w / per_period;
  const Eigen::MatrixXd lhs = loop.E - 0.5 * h * loop.A;
  const Eigen::MatrixXd rhs = loop.E + 0.5 * h * loop.A;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(lhs);
  auto forcing = [&](double t) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(nx);
    b.segment(n, n) = (f * std::exp(cd(0, w * t))).real();
    return b;
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nx);
  Eigen::VectorXcd harmonic = Eigen::VectorXcd::Zero(nx);
  const int steps = periods * per_period;
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    x = lu.solve(rhs * x + 0.5 * h * (forcing(t) + forcing(t + h)));
    if (k + 1 > steps - window * per_period) {
      harmonic += x * std::exp(cd(0, -w * (t + h)));  // X = (2/N) Σ x_k e^{−iΩt_k}
    }
  }
  harmonic *= 2.0 / (window * per_period);
  const Eigen::VectorXcd current = loop.C_i.cast<cd>() * harmonic;
  std::vector<cd> sim_current(current.data(), current.data() + current.size());
  const double e_current = RelativeError(sim_current, phasor.current_A);
  // Force from the simulated actuator-plane displacement and current (k_x x + k_i i).
  std::vector<cd> sim_force;
  for (std::size_t k = 0; k < d.ambs().size(); ++k) {
    const control::AmbPlacement& p = d.ambs()[k];
    const Eigen::Vector2cd xb = control::ControlAxisRotation(p.amb.control_axis_angle_rad) *
                                (p.actuator_rows * harmonic.head(n));
    const control::AmbLinearization g = p.Gains();
    for (int a = 0; a < 2; ++a) {
      sim_force.push_back(g.position_stiffness_N_m * xb[a] +
                          g.current_gain_N_A * current[2 * k + a]);
    }
  }
  const double e_force = RelativeError(sim_force, phasor.force_N);
  std::printf(
      "[ achieved ] 3000 RPM, Table 4.5 design: |i| AMB1 %.4f A, |F| AMB1 %.2f N; simulation vs "
      "phasor: current %.2e, force %.2e (%d steps)\n",
      std::abs(phasor.current_A[0]), std::abs(phasor.force_N[0]), e_current, e_force, steps);
  EXPECT_LT(e_current, kTimeDomainTolerance);
  EXPECT_LT(e_force, kTimeDomainTolerance);
}

TEST(AmbImbalance, ModalResponseConvergesToTheFullFiniteElementModel) {
  NcvAmbDrivelineSpec corrected = Spec(20);
  corrected.static_correction = true;
  const NcvAmbDriveline d20(Spec(20)), d41(Spec(41)), dsc(corrected);
  const model::RotorModel& fe = d20.fe_model();
  // The full model: FE matrices, AMBs placed on FE DOFs, the same controller. J_L acts on the
  // load end's torsion only, which the lateral imbalance does not excite at zero misalignment.
  const std::vector<control::AmbPlacement> fe_ambs = PlaceAmbs(fe, d20.spec().ambs);
  const control::AmbFeedback fb_fe = control::UniformFeedback(fe_ambs, Table45());
  const analysis::SynchronousExcitation exc = ReferenceExcitation(fe, {});
  const std::vector<const NcvAmbDriveline*> models = {&d20, &d41, &dsc};
  std::vector<double> worst(models.size(), 0.0);
  for (double rpm : {1500.0, 3000.0, 4815.0}) {
    const double w = rpm * units::kRpmToRadPerS;
    control::SecondOrderPlant full;
    full.mass = fe.mass();
    full.damping = fe.damping() + w * fe.gyroscopic();
    full.stiffness = fe.stiffness() + fe.load_stiffness() + w * fe.rotating_damping();
    const control::AxisPhasors ref =
        control::SynchronousAxisResponse(full, fb_fe, analysis::SynchronousForce(fe, exc, w), w);
    for (std::size_t i = 0; i < models.size(); ++i) {
      const NcvAmbDriveline& d = *models[i];
      const control::AxisPhasors m = control::SynchronousAxisResponse(
          d.NominalPlant(w), control::UniformFeedback(d.ambs(), Table45()),
          ModalSynchronousForce(d, exc, w), w);
      worst[i] = std::max({worst[i], RelativeError(m.current_A, ref.current_A),
                           RelativeError(m.force_N, ref.force_N)});
    }
  }
  std::printf(
      "[ achieved ] modal vs full FE (%d DOFs), 1500/3000/4815 RPM: 20 modes %.2e, 41 modes "
      "%.2e, 20 modes + static correction (%d) %.2e\n",
      fe.num_dofs(), worst[0], worst[1], dsc.num_modes(), worst[2]);
  EXPECT_LT(worst[2], kModalVsFeTolerance);
  EXPECT_LT(worst[1], worst[0]);
}

TEST(AmbImbalance, BalanceGradeGivesEachSegmentItsIsoPermissibleUnbalance) {
  const NcvAmbDriveline d(Spec(9));
  const model::RotorModel& fe = d.fe_model();
  const double grade = 6.3, speed = 5000 * units::kRpmToRadPerS;
  ReferenceImbalance ref;
  ref.midspan_eccentricity_m = MidspanEccentricityForBalanceGrade(grade, speed);
  const analysis::SynchronousExcitation exc = ReferenceExcitation(fe, ref);
  ASSERT_EQ(exc.eccentricity.size(), 2u);
  double worst = 0;
  for (const analysis::EccentricityDistribution& e : exc.eccentricity) {
    double lumped = 0;  // ∫ ρA e ds of this segment, as tributary point unbalances
    for (const analysis::PointUnbalance& u : analysis::LumpedPointUnbalances(fe, {e})) {
      lumped += u.magnitude_kg_m;
    }
    const model::SegmentSpec& s = fe.segments()[e.segment];
    const double mass = s.section.density_kg_m3 * s.section.area_m2 * s.length_m;
    const double iso = analysis::PermissibleResidualUnbalanceKgM(grade, mass, speed);
    worst = std::max(worst, std::abs(lumped - iso) / iso);
  }
  const double back = BalanceGradeOfMidspanEccentricity(ref.midspan_eccentricity_m, speed);
  std::printf(
      "[ achieved ] G 6.3 at 5000 RPM: e_cc = %.4g m; segment unbalance vs ISO %.2e; "
      "thesis e_cc 2e-4 m = G %.1f mm/s\n",
      ref.midspan_eccentricity_m, worst, BalanceGradeOfMidspanEccentricity(2e-4, speed));
  EXPECT_LT(worst, kGradeTolerance);
  EXPECT_NEAR(back, grade, 1e-12 * grade);
  ref.segment_phases_rad = {0.0};
  EXPECT_THROW(ReferenceExcitation(fe, ref), InputError);
}

TEST(AmbImbalance, SweepOnTheDrivelineReportsTheTableMaximaAgainstTheAmbLimits) {
  const NcvAmbDriveline d(Spec(20));
  const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), Table45());
  control::SynchronousSweepOptions o;
  for (int i = 0; i <= 5; ++i) o.speeds_rad_s.push_back(1000.0 * i * units::kRpmToRadPerS);
  const control::SynchronousSweepResult r =
      EvaluateAmbImbalance(d, fb, ReferenceExcitation(d.fe_model(), {}), o);
  std::printf("[ achieved ] Table 4.5 design, e_cc 2e-4 m, 0-5000 RPM: %s\n", r.message.c_str());
  ASSERT_TRUE(r.stable);
  ASSERT_EQ(r.ambs.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const control::AmbPeak& p = r.ambs[k];
    EXPECT_EQ(p.peak_current_A, r.current_amplitude_A.middleCols(2 * k, 2).maxCoeff());
    EXPECT_EQ(p.peak_force_N, r.force_amplitude_N.middleCols(2 * k, 2).maxCoeff());
    EXPECT_EQ(p.current_limit_A, control::MaxControlCurrent(d.ambs()[k].amb));
    EXPECT_EQ(p.force_limit_N, 445.0);
  }
  // The response at zero speed is zero (the force is m e Ω²); the grid is ascending.
  EXPECT_EQ(r.speeds_rad_s.front(), 0.0);
  EXPECT_EQ(r.current_amplitude_A.row(0).maxCoeff(), 0.0);
  EXPECT_TRUE(std::is_sorted(r.speeds_rad_s.begin(), r.speeds_rad_s.end()));
}

}  // namespace
}  // namespace design::robust
