// The forced periodic closed loop of Configuration I by harmonic balance, and the MHAVC on it,
// each against an independent computation:
//  - without misalignment and torque the loop is LTI: T_yu is block-diagonal in the harmonics
//    with the closed-loop frequency response G(ikΩ) (control::DescriptorFrequencyResponse, a
//    Hessenberg pencil solve) in each block, and Y_d is G_d(iΩ) times the imbalance;
//  - with misalignment and torque: the Fourier coefficients of the periodic orbit by time
//    integration (harmonic::PeriodicOrbitByIntegration, adaptive Dormand–Prince);
//  - MHAVC: the iterated update (Eq. 4.25 on the exact T_yu) converges to the closed form of
//    Eq. 4.32 when ρ(Λ) < 1 and diverges when ρ(Λ) > 1; with an exact estimate Λ = 0 and, for
//    w_eff = 0, the vibration is cancelled (the LTI influence-coefficient result);
//  - RMS and peak of a stacked steady state against closed forms; refusals.

#include "design/robust/harmonic_response.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/control/frequency_response.h"
#include "design/control/synchronous_response.h"
#include "design/core/error.h"
#include "design/core/units.h"
#include "design/harmonic/periodic_orbit.h"
#include "design/robust/amb_imbalance.h"
#include "design/study/configuration_one.h"
#include "nine_mode_driveline.h"

namespace design::robust {
namespace {

using Complex = std::complex<double>;

// Configuration I with 9 modes (the smallest count that keeps the bending pairs whole), so the
// time integration below stays small.
const NcvAmbDriveline& Driveline() { return test_support::NineModeConfigurationOne(); }

DrivelinePeriodicPlant PlantAt(double rpm, double torque, double deg) {
  DrivelineOperatingPoint p;
  p.speed_rad_s = rpm * units::kRpmToRadPerS;
  p.load_torque_N_m = torque;
  p.misalignment_v_rad = deg * units::kPi / 180;
  return Driveline().Plant(p, Driveline().Kinematics(p));
}

control::AmbFeedback Feedback() {
  return control::UniformFeedback(Driveline().ambs(), control::AxisControllerOptions{});
}

Eigen::VectorXcd Imbalance(double rpm) {
  return ModalSynchronousForce(Driveline(), ReferenceExcitation(Driveline().fe_model(), {}),
                               rpm * units::kRpmToRadPerS);
}

HarmonicResponseOptions Tight(int nh) {
  HarmonicResponseOptions o;
  o.num_harmonics = nh;
  o.relative_tolerance = 1e-11;
  o.max_balance_harmonics = 40;
  o.floquet.multiplier_tolerance = 1e-8;
  return o;
}

TEST(HarmonicResponse, WithoutMisalignmentAndTorqueItIsTheLtiFrequencyResponse) {
  const double rpm = 4815;
  const DrivelinePeriodicPlant plant = PlantAt(rpm, 0, 0);
  const Eigen::VectorXcd imb = Imbalance(rpm);
  const int nh = 3;
  const HarmonicResponse r = ComputeHarmonicResponse(plant, Feedback(), imb, Tight(nh));
  ASSERT_TRUE(r.status.ok) << r.status.message;
  EXPECT_TRUE(r.converged);

  const double w = rpm * units::kRpmToRadPerS;
  control::ClosedLoopPorts ports;
  ports.disturbance_forces = Eigen::MatrixXd::Identity(plant.mass.rows(), plant.mass.rows());
  const control::ClosedLoop loop =
      control::AssembleClosedLoop(Driveline().NominalPlant(w), Feedback(), ports);
  const int na = loop.layout.num_axes;
  std::vector<double> freqs;
  for (int k = 0; k <= nh; ++k) freqs.push_back(k * w);
  const std::vector<Eigen::MatrixXcd> g =
      control::DescriptorFrequencyResponse(loop.E, loop.A, loop.B_u, loop.C_y, {}, freqs);
  Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(r.T_yu.rows(), r.T_yu.cols());
  ref.topLeftCorner(na, na) = g[0].real();
  for (int k = 1; k <= nh; ++k) {
    const int s = (2 * k - 1) * na, c = 2 * k * na;
    ref.block(s, s, na, na) = g[k].real();   // sin -> sin
    ref.block(c, s, na, na) = g[k].imag();   // sin -> cos
    ref.block(s, c, na, na) = -g[k].imag();  // cos -> sin
    ref.block(c, c, na, na) = g[k].real();   // cos -> cos
  }
  const double scale = ref.cwiseAbs().maxCoeff();
  std::cout << "[ achieved ] max |T_yu - LTI| / max = "
            << (r.T_yu - ref).cwiseAbs().maxCoeff() / scale << "\n";
  EXPECT_LT((r.T_yu - ref).cwiseAbs().maxCoeff(), 1e-8 * scale);

  const std::vector<Eigen::MatrixXcd> gd = control::DescriptorFrequencyResponse(
      loop.E, loop.A, loop.B_d * imb.real(), loop.C_y, {}, {w});
  const std::vector<Eigen::MatrixXcd> gdi = control::DescriptorFrequencyResponse(
      loop.E, loop.A, loop.B_d * imb.imag(), loop.C_y, {}, {w});
  const Eigen::VectorXcd y1 = gd[0].col(0) + Complex(0, 1) * gdi[0].col(0);  // phasor of y
  Eigen::VectorXd yref = Eigen::VectorXd::Zero(r.Y_d.size());
  yref.segment(na, na) = -y1.imag();     // y_s1
  yref.segment(2 * na, na) = y1.real();  // y_c1
  EXPECT_LT((r.Y_d - yref).cwiseAbs().maxCoeff(), 1e-8 * yref.cwiseAbs().maxCoeff());
}

TEST(HarmonicResponse, MisalignedAndLoadedLoopEqualsTheTimeIntegration) {
  const double rpm = 3000;
  const DrivelinePeriodicPlant plant = PlantAt(rpm, 2000, 6);
  ASSERT_GT(plant.forcing.MaxAbsCoefficient(), 0.0);
  const Eigen::VectorXcd imb = Imbalance(rpm);
  const HarmonicResponse r = ComputeHarmonicResponse(plant, Feedback(), imb, Tight(4));
  ASSERT_TRUE(r.status.ok) << r.status.message;
  ASSERT_TRUE(r.converged) << r.relative_change;
  const int nh = 2;  // compared with the integration (fewer accumulator states)

  // The forcing beyond 4Ω is left out of both: truncate the plant's series.
  DrivelinePeriodicPlant cut = plant;
  coupling::PeriodicMatrix f(plant.forcing.rows(), 1, 2);
  f.mutable_cos(0) = plant.forcing.mean();
  for (int k = 1; k <= std::min(2, plant.forcing.num_harmonics()); ++k) {
    f.mutable_cos(k) = plant.forcing.cos(k);
    f.mutable_sin(k) = plant.forcing.sin(k);
  }
  cut.forcing = f;
  // The integration's disturbance written out here (the NCV mean, 2Ω and 4Ω terms and the
  // imbalance at Ω), not taken from MakeForcedLoop, so that the forcing assembly is checked too.
  Eigen::MatrixXcd d = Eigen::MatrixXcd::Zero(plant.mass.rows(), 5);
  d.col(0) = f.mean().col(0).cast<Complex>();
  for (int k = 1; k <= 2; ++k) {
    d.col(2 * k) =
        0.5 * (f.cos(k).col(0).cast<Complex>() - Complex(0, 1) * f.sin(k).col(0).cast<Complex>());
  }
  d.col(1) += 0.5 * imb;
  const ForcedLoop loop = MakeForcedLoop(cut, Feedback(), imb, true);
  floquet::DormandPrinceOptions dopri;
  dopri.relative_tolerance = 1e-10;
  dopri.absolute_tolerance = 1e-16;
  const harmonic::IntegratedOrbit orbit = harmonic::PeriodicOrbitByIntegration(
      loop.system, 2, loop.ports.B_d.cast<Complex>() * d, loop.ports.C_y, nh, dopri);
  ASSERT_TRUE(orbit.ok);
  const Eigen::VectorXd& ref = orbit.coefficients;
  const HarmonicResponse rc = ComputeHarmonicResponse(cut, Feedback(), imb, Tight(nh));
  ASSERT_TRUE(rc.status.ok);
  const double scale = ref.cwiseAbs().maxCoeff();
  const double err = (rc.Y_d - ref).cwiseAbs().maxCoeff() / scale;
  std::cout << "[ achieved ] N = " << rc.balance_harmonics
            << ", max |Y_d HB - integration| / max = " << err << "\n";
  EXPECT_LT(err, 1e-7);
  // The 2Ω terms couple the harmonics: a cos Ωt input on axis 0 answers at 3Ω too.
  const int na = r.num_axes;
  EXPECT_GT(r.T_yu.col(2 * na).segment(5 * na, 2 * na).norm(), 1e-6 * r.T_yu.col(2 * na).norm());
}

TEST(HarmonicResponse, MhavcConvergesToEquation432IffTheSpectralRadiusIsBelowOne) {
  const double rpm = 3000;
  const HarmonicResponseOptions o = Tight(2);
  const HarmonicResponse actual =
      ComputeHarmonicResponse(PlantAt(rpm, 2000, 6), Feedback(), Imbalance(rpm), o);
  const HarmonicResponse nominal =
      ComputeHarmonicResponse(PlantAt(rpm, 0, 0), Feedback(), Imbalance(rpm), o);
  ASSERT_TRUE(actual.status.ok && nominal.status.ok);
  auto iterate = [&](const HarmonicResponse& estimate, const AvcWeights& w, int steps) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(actual.T_yu.cols());
    for (int i = 0; i < steps; ++i) {
      u = AvcUpdate(estimate.T_yu, w, u, actual.T_yu * u + actual.Y_d);
    }
    return u;
  };
  // The thesis's estimate (the nominal loop at the same speed) with w_eff = 1e-9 m^2/A^2.
  const AvcWeights w{1.0, 1e-9};
  const AvcSteadyState s = AnalyzeAvc(actual, nominal, w);
  ASSERT_TRUE(s.converges) << s.spectral_radius;
  const Eigen::VectorXd u = iterate(nominal, w, 400);
  EXPECT_LT((u - s.U_c).norm(), 1e-8 * s.U_c.norm()) << "rho = " << s.spectral_radius;
  EXPECT_LT(Levels(s.Y_c, actual.num_axes, 2).overall_rms,
            Levels(actual.Y_d, actual.num_axes, 2).overall_rms);
  // A wrong-signed estimate: Λ = 2 [TᵀT + R]⁻¹ TᵀT, ρ near 2 once w_eff is small against
  // the squared gains of T (~1e-12 m²/A²): divergence.
  HarmonicResponse flipped = actual;
  flipped.T_yu = -actual.T_yu;
  const AvcWeights small{1.0, 1e-18};
  const AvcSteadyState d = AnalyzeAvc(actual, flipped, small);
  ASSERT_GT(d.spectral_radius, 1.0);
  EXPECT_GT(iterate(flipped, small, 60).norm(), 1e3 * d.U_c.norm());
}

TEST(HarmonicResponse, AnExactEstimateCancelsTheVibrationAsTheLtiInfluenceCoefficients) {
  const double rpm = 4815;
  const HarmonicResponse r =
      ComputeHarmonicResponse(PlantAt(rpm, 0, 0), Feedback(), Imbalance(rpm), Tight(2));
  ASSERT_TRUE(r.status.ok);
  // The PID integrator makes the mean block of T_yu zero (a constant current command moves no
  // sensor in steady state): those inputs drop out, and U is the minimum-norm least-squares
  // solution U = −T⁺ Y_d (pseudo-inverse by a complete orthogonal decomposition here).
  const std::vector<Eigen::Index> inputs = AvcInputs(r.T_yu);
  EXPECT_EQ(inputs.size(), static_cast<std::size_t>(r.T_yu.cols() - r.num_axes));
  EXPECT_EQ(inputs.front(), r.num_axes);  // the mean block is the one left out
  const AvcSteadyState s = AnalyzeAvc(r, r, {1.0, 0.0});
  EXPECT_LT(s.spectral_radius, 1e-8);
  EXPECT_LT(s.Y_c.norm(), 1e-8 * r.Y_d.norm());
  const Eigen::VectorXd u = -r.T_yu.completeOrthogonalDecomposition().solve(r.Y_d);
  EXPECT_LT((s.U_c - u).norm(), 1e-8 * u.norm());
}

// Without misalignment and torque the harmonics decouple and only the imbalance (1Ω) drives
// the loop: the MHAVC with n_h = 4 gives at 1Ω the input of the single-harmonic SAVC (n_h = 1),
// and nothing at the other harmonics.
TEST(HarmonicResponse, WithoutMisalignmentMhavcReducesToSavc) {
  const double rpm = 4815;
  const HarmonicResponse r4 =
      ComputeHarmonicResponse(PlantAt(rpm, 0, 0), Feedback(), Imbalance(rpm), Tight(4));
  const HarmonicResponse r1 =
      ComputeHarmonicResponse(PlantAt(rpm, 0, 0), Feedback(), Imbalance(rpm), Tight(1));
  ASSERT_TRUE(r4.status.ok && r1.status.ok);
  const AvcWeights w{1.0, 1e-12};
  const AvcSteadyState m = AnalyzeAvc(r4, r4, w);
  const AvcSteadyState s = AnalyzeAvc(r1, r1, w);
  const int na = r4.num_axes;
  EXPECT_LT((m.U_c.segment(na, 2 * na) - s.U_c.segment(na, 2 * na)).norm(), 1e-9 * s.U_c.norm());
  EXPECT_LT(m.U_c.segment(3 * na, 6 * na).norm(), 1e-9 * s.U_c.norm());
  EXPECT_LT(m.U_c.head(na).norm(), 1e-12 * s.U_c.norm());
}

// The AMB forces of the harmonic response (F = k_x x_b + k_i i along the control axes) against
// control::SynchronousAxisResponse, an independent LTI solve that forms the force from its own
// coil-plane displacement and current phasors: without misalignment and torque the synchronous
// block of F_d is the imbalance response's force phasor, and every other harmonic is zero.
TEST(HarmonicResponse, AmbForcesAreTheLtiSynchronousForces) {
  const double rpm = 4815;
  const DrivelinePeriodicPlant plant = PlantAt(rpm, 0, 0);
  const Eigen::VectorXcd imb = Imbalance(rpm);
  const int nh = 2;
  const HarmonicResponse r = ComputeHarmonicResponse(plant, Feedback(), imb, Tight(nh));
  ASSERT_TRUE(r.status.ok) << r.status.message;
  const double w = rpm * units::kRpmToRadPerS;
  const control::AxisPhasors p =
      control::SynchronousAxisResponse(Driveline().NominalPlant(w), Feedback(), imb, w);
  const int na = r.num_axes;
  ASSERT_EQ(r.F_d.size(), (2 * nh + 1) * na);
  double scale = 0;
  for (int j = 0; j < na; ++j) scale = std::max(scale, std::abs(p.force_N[j]));
  for (int j = 0; j < na; ++j) {
    // Re(F e^{iwt}) = Re F cos wt − Im F sin wt: sin coefficient −Im F, cos coefficient Re F.
    EXPECT_NEAR(r.F_d(na + j), -p.force_N[j].imag(), 1e-8 * scale) << j;
    EXPECT_NEAR(r.F_d(2 * na + j), p.force_N[j].real(), 1e-8 * scale) << j;
  }
  EXPECT_LT(r.F_d.head(na).cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_LT(r.F_d.tail(2 * na).cwiseAbs().maxCoeff(), 1e-10 * scale);
  // Likewise the coil-plane displacement X_d against the LTI solve's actuator-plane phasor
  // (the sensor-plane Y_d differs from it: the sensors are 25.4 mm off the coils).
  ASSERT_EQ(r.X_d.size(), (2 * nh + 1) * na);
  double x_scale = 0, sensor_gap = 0;
  for (int j = 0; j < na; ++j) x_scale = std::max(x_scale, std::abs(p.actuator_displacement_m[j]));
  for (int j = 0; j < na; ++j) {
    EXPECT_NEAR(r.X_d(na + j), -p.actuator_displacement_m[j].imag(), 1e-8 * x_scale) << j;
    EXPECT_NEAR(r.X_d(2 * na + j), p.actuator_displacement_m[j].real(), 1e-8 * x_scale) << j;
    sensor_gap = std::max(sensor_gap, std::abs(r.Y_d(2 * na + j) - r.X_d(2 * na + j)));
  }
  EXPECT_LT(r.X_d.head(na).cwiseAbs().maxCoeff(), 1e-10 * x_scale);
  EXPECT_GT(sensor_gap, 1e-3 * x_scale);
  // T_xu carries the same plane: the force per input current is k_x T_xu + k_i T_iu.
  ASSERT_EQ(r.T_xu.rows(), r.T_fu.rows());
  Eigen::VectorXd k_x(na), k_i(na);
  for (int j = 0; j < na; ++j) {
    const control::AmbLinearization g = Driveline().ambs()[static_cast<std::size_t>(j / 2)].Gains();
    k_x(j) = g.position_stiffness_N_m;
    k_i(j) = g.current_gain_N_A;
  }
  const Eigen::MatrixXd f = k_x.replicate(2 * nh + 1, 1).asDiagonal() * r.T_xu +
                            k_i.replicate(2 * nh + 1, 1).asDiagonal() * r.T_iu;
  EXPECT_LT((f - r.T_fu).cwiseAbs().maxCoeff(), 1e-10 * r.T_fu.cwiseAbs().maxCoeff());
  ASSERT_EQ(r.force_capacity_N.size(), na);
  EXPECT_EQ(r.force_capacity_N(0), Driveline().spec().ambs[0].amb.peak_force_N);
  std::cout << "[ achieved ] largest synchronous AMB force " << scale
            << " N, coil-plane displacement " << x_scale << " m (sensor plane differs by up to "
            << sensor_gap << " m)\n";
}

TEST(HarmonicResponse, LevelsOfSinusoidsMatchClosedForms) {
  // Two axes, n_h = 2: axis 0 y = 3 sin t + 4 cos t, axis 1 y = 1 + cos 2t.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(10);
  y(2) = 3;  // s1, axis 0
  y(4) = 4;  // c1, axis 0
  y(1) = 1;  // mean, axis 1
  y(9) = 1;  // c2, axis 1
  const SteadyStateLevels l = Levels(y, 2, 2);
  EXPECT_NEAR(l.rms(0), 5 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(l.peak(0), 5.0, 1e-12);
  EXPECT_NEAR(l.rms(1), std::sqrt(1.5), 1e-14);
  EXPECT_NEAR(l.peak(1), 2.0, 1e-12);
  EXPECT_NEAR(l.overall_rms, std::sqrt((12.5 + 1.5) / 2), 1e-14);
  EXPECT_NEAR(l.overall_peak, 5.0, 1e-12);
  // Harmonic amplitudes: axis 0 has 5 at k = 1 only, axis 1 the mean 1 and 1 at k = 2.
  ASSERT_EQ(l.harmonic_amplitude.rows(), 2);
  ASSERT_EQ(l.harmonic_amplitude.cols(), 3);
  EXPECT_NEAR(l.harmonic_amplitude(0, 1), 5.0, 1e-14);
  EXPECT_EQ(l.harmonic_amplitude(0, 0), 0.0);
  EXPECT_EQ(l.harmonic_amplitude(0, 2), 0.0);
  EXPECT_EQ(l.harmonic_amplitude(1, 0), 1.0);
  EXPECT_EQ(l.harmonic_amplitude(1, 1), 0.0);
  EXPECT_NEAR(l.harmonic_amplitude(1, 2), 1.0, 1e-14);
  // Parseval ties them to the RMS: rms^2 = a_0^2 + sum a_k^2 / 2.
  for (int i = 0; i < 2; ++i) {
    const Eigen::RowVectorXd a = l.harmonic_amplitude.row(i);
    EXPECT_NEAR(l.rms(i) * l.rms(i), a(0) * a(0) + 0.5 * a.tail(2).squaredNorm(), 1e-13);
  }
}

TEST(HarmonicResponse, NoSteadyStateOrBadInputIsRefused) {
  EXPECT_THROW(ComputeHarmonicResponse(PlantAt(0, 0, 0), Feedback(), {}), InputError);
  HarmonicResponseOptions bad;
  bad.num_harmonics = 0;
  EXPECT_THROW(ComputeHarmonicResponse(PlantAt(3000, 0, 0), Feedback(), {}, bad), InputError);
  // Below the levitation limit the loop is unstable: no steady state, no numbers.
  control::AxisControllerOptions weak;
  weak.pid.kp_A_m = 1000;
  const HarmonicResponse r = ComputeHarmonicResponse(
      PlantAt(3000, 0, 0), control::UniformFeedback(Driveline().ambs(), weak), {});
  EXPECT_FALSE(r.status.ok);
  EXPECT_NE(r.status.message.find("not stable"), std::string::npos) << r.status.message;
  EXPECT_EQ(r.T_yu.size(), 0);
  EXPECT_THROW(AnalyzeAvc(r, r, {}), InputError);
  const HarmonicResponse ok = ComputeHarmonicResponse(PlantAt(3000, 0, 0), Feedback(), {});
  EXPECT_THROW(AnalyzeAvc(ok, ok, {1.0, -1.0}), InputError);
}

}  // namespace
}  // namespace design::robust
