// The time-domain simulation of the PID + sampled MHAVC loop (Configuration I, 9 modes), each
// result against something independent of the simulator:
//  - the equations: Derivative's linear part against E(θ)⁻¹ A(θ) x assembled here from the
//    Fourier coefficients (FourierMatrix::EvaluateAtPhase and a full LU);
//  - the integrator (ETDRK4 with the stiff mean loop exact) against a classical RK4 with a step
//    50× smaller on the same equations, with and without saturation and contact, and its
//    fourth order by step halving;
//  - the sampled loop in steady state: the estimated harmonics Ŷ_i equal the harmonic-balance
//    prediction T_yu U_i + Y_d of the same input (a second method of the code base);
//  - MHAVC: with the estimate T̂ = α T_yu (and w_eff = 0) Λ = (1 − 1/α) I exactly, so a case with
//    ρ = 0.5 converges and one with ρ = 1.5 diverges in simulation, each at the predicted rate
//    per update;
//  - contact: the force law against its closed form; a checkpoint resumes bit for bit.

#include "design/robust/avc_simulation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/floquet/expm.h"
#include "design/harmonic/harmonic_balance.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_simulation_case.h"
#include "design/study/configuration_one.h"
#include "nine_mode_driveline.h"

namespace design::robust {
namespace {

const NcvAmbDriveline& Driveline() { return test_support::NineModeConfigurationOne(); }

control::AmbFeedback Feedback() {
  return control::UniformFeedback(Driveline().ambs(), study::ConfigurationOneController());
}

struct Case {
  DrivelinePeriodicPlant plant;
  Eigen::VectorXcd imbalance;
  ForcedLoop forced;
  double speed{0};
};

Case MakeCase(double rpm, double torque, double deg) {
  Case c;
  DrivelineOperatingPoint p;
  p.speed_rad_s = rpm * units::kRpmToRadPerS;
  p.load_torque_N_m = torque;
  p.misalignment_v_rad = deg * units::kDegToRad;
  c.speed = p.speed_rad_s;
  c.plant = Driveline().Plant(p, Driveline().Kinematics(p));
  c.imbalance = ModalSynchronousForce(Driveline(), ReferenceExcitation(Driveline().fe_model(), {}),
                                      p.speed_rad_s);
  c.forced = MakeForcedLoop(c.plant, Feedback(), c.imbalance, true);
  return c;
}

const Case& Thesis() {  // Figs. 4.18-4.21: 4815 RPM, 488 N m, 6 deg
  static const Case c = MakeCase(4815, 488, 6);
  return c;
}

HarmonicResponseOptions Tight(int nh) {
  HarmonicResponseOptions o;
  o.num_harmonics = nh;
  o.relative_tolerance = 1e-10;
  o.max_balance_harmonics = 40;
  return o;
}

AvcSimulationOptions Quiet(double duration) {
  AvcSimulationOptions o;
  o.duration_s = duration;
  o.avc = false;
  o.saturation = false;
  o.contact.enabled = false;
  return o;
}

TEST(AvcSimulation, DerivativeIsTheDescriptorLoop) {
  const Case& c = Thesis();
  const int nh = 2;
  const int na = c.forced.ports.layout.num_axes;
  AvcSimulation sim(MakeSimulatedLoop(c.forced, Feedback(), c.speed), Quiet(1.0), Eigen::MatrixXd(),
                    nh);
  const int n = sim.num_states();
  const Eigen::VectorXd x = 1e-5 * Eigen::VectorXd::Random(n);
  const Eigen::VectorXd u = Eigen::VectorXd::Random(na);
  const double t = 0.0123, angle = c.speed * t;
  Eigen::VectorXd xdot;
  sim.Derivative(t, angle, x, u, Eigen::VectorXd::Zero(na), &xdot);
  Eigen::MatrixXd e(n, n), a(n, n);
  c.forced.system.E->EvaluateAtPhase(2 * angle, e);
  c.forced.system.A.EvaluateAtPhase(2 * angle, a);
  Eigen::VectorXd f = c.forced.forcing.col(0).real();
  for (int k = 1; k < c.forced.forcing.cols(); ++k)
    f += 2 * (c.forced.forcing.col(k) * std::polar(1.0, k * angle)).real();
  const Eigen::VectorXd ref = e.fullPivLu().solve(a * x + f + c.forced.ports.B_u * u);
  const double err = (xdot - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
  std::cout << "[ achieved ] max |xdot - E^-1 (A x + f + B_u u)| / max = " << err << "\n";
  EXPECT_LT(err, 1e-12);
}

// Classical RK4 of the simulator's equations with the inputs held per sample, as the reference.
Eigen::VectorXd Rk4(const AvcSimulation& sim, const AvcSimulationState& start, long samples,
                    int substeps) {
  const double ts = 1.0 / sim.options().sample_rate_Hz;
  const double h = ts / substeps;
  const int na = sim.num_axes(), nh = sim.num_harmonics();
  const control::ClosedLoop& p = sim.loop().ports;
  Eigen::VectorXd x = start.x, k1, k2, k3, k4;
  for (long s = 0; s < samples; ++s) {
    const double t = s * ts;
    const double angle = sim.Speed(0) * t;
    Eigen::VectorXd u = start.U.head(na);
    for (int k = 1; k <= nh; ++k)
      u += std::sin(k * angle) * start.U.segment((2 * k - 1) * na, na) +
           std::cos(k * angle) * start.U.segment(2 * k * na, na);
    const Eigen::VectorXd held = p.C_c * x;
    for (int j = 0; j < substeps; ++j) {
      const double t0 = t + j * h, w = sim.Speed(0);
      sim.Derivative(t0, w * t0, x, u, held, &k1);
      sim.Derivative(t0 + h / 2, w * (t0 + h / 2), x + h / 2 * k1, u, held, &k2);
      sim.Derivative(t0 + h / 2, w * (t0 + h / 2), x + h / 2 * k2, u, held, &k3);
      sim.Derivative(t0 + h, w * (t0 + h), x + h * k3, u, held, &k4);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return x;
}

TEST(AvcSimulation, ExponentialIntegratorMatchesSmallStepRungeKutta) {
  const Case& c = Thesis();
  const int nh = 2;
  for (int variant = 0; variant < 3; ++variant) {
    AvcSimulationOptions o = Quiet(0.05);
    o.avc = true;  // held U below, never updated (first update after the run)
    o.avc_start_s = 1.0;
    // 1: saturation engaged by a large input; 2: contact (without saturation, so that the
    // input can push the journals onto their backup bearings).
    o.saturation = variant == 1;
    o.contact.enabled = variant == 2;
    const int na = c.forced.ports.layout.num_axes;
    AvcSimulation sim(MakeSimulatedLoop(c.forced, Feedback(), c.speed), o,
                      Eigen::MatrixXd::Zero((2 * nh + 1) * na, (2 * nh + 1) * na), nh);
    AvcSimulationState s = sim.InitialState();
    s.U.setZero();
    const double scale = variant == 0 ? 1.0 : 100.0;
    s.U(na + 0) = 0.3 * scale;  // sin Ωt on axis 0 [A]
    s.U(2 * na + 3) = 0.2 * scale;
    s.U(4 * na + 5) = 0.1 * scale;  // cos 2Ωt on axis 5
    const AvcSimulationState start = s;
    const auto t0 = std::chrono::steady_clock::now();
    AdvanceAvcSimulation(sim, &s);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long samples = s.sample;
    const Eigen::VectorXd ref = Rk4(sim, start, samples, 50 * sim.steps_per_sample());
    const double err = (s.x - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
    int sat = 0, contact = 0;
    for (const RevolutionSummary& r : s.revolutions) {
      sat += r.saturated_samples;
      contact += r.contact_samples;
    }
    std::cout << "[ achieved ] variant " << variant << ": steps/sample " << sim.steps_per_sample()
              << " (rate " << sim.explicit_rate_bound_per_s() << " 1/s), saturated samples " << sat
              << ", contact samples " << contact << ", max |x - RK4| / max = " << err << " ("
              << wall << " s wall)\n";
    EXPECT_LT(err, 1e-6);
    if (variant == 1) {
      EXPECT_GT(sat, 10);
    }
    if (variant == 2) {
      EXPECT_GT(contact, 10);
    }
  }
}

// The loop started on its periodic orbit (the PID loop long settled) under the sampled
// estimator, U held at 0: every window's Ŷ equals (a) the same estimator applied to the
// harmonic-balance orbit sampled at the same instants (the integrator's and the balance's
// errors only) and (b) the balance's coefficients Y_d themselves, to within the estimator's
// leakage: the window of round(N_p T_p f_s) samples is not exactly N_p revolutions, and the
// response's harmonics above n_h leak into the retained ones by ~T_s / T_conv of their size.
TEST(AvcSimulation, SteadyHarmonicsEqualTheHarmonicBalance) {
  const Case& c = Thesis();
  const int nh = 2;
  const HarmonicResponse hb = ComputeHarmonicResponse(c.plant, Feedback(), c.imbalance, Tight(nh));
  ASSERT_TRUE(hb.status.ok) << hb.status.message;
  const int na = hb.num_axes;
  AvcSimulationOptions o = Quiet(3.5);
  o.avc = true;
  o.avc_start_s = 1.0;
  o.update_period_s = 1.0;
  // w_eff far above the squared gains of T_yu: the update leaves U at ~0; we read the windows.
  o.weights = {1.0, 1e6};
  AvcSimulation sim(MakeSimulatedLoop(c.forced, Feedback(), c.speed), o, hb.T_yu, nh);
  AvcSimulationState s = sim.InitialState();
  s.x = PeriodicOrbitStart(sim.loop());
  AdvanceAvcSimulation(sim, &s);
  ASSERT_EQ(s.updates.size(), 3u);

  // The orbit by an independent balance at a higher truncation, through the same estimator.
  harmonic::HarmonicBalance balance({40, 2});
  ASSERT_TRUE(balance.Factorize(c.forced.system).ok);
  const Eigen::MatrixXcd orbit = balance.Solve(c.forced.forcing);
  const double fs = o.sample_rate_Hz;
  const long window = std::lround(sim.estimator_window_s() * fs);
  for (const AvcUpdateRecord& r : s.updates) {
    ASSERT_LT(r.input.norm(), 1e-12);
    const long end = std::lround(r.time_s * fs);
    HarmonicCoefficientEstimator est(na, nh);
    for (long k = end - window; k < end; ++k) {
      const double t = k / fs;
      est.Add(c.forced.ports.C_y * harmonic::EvaluateSeries(orbit, c.speed, t), c.speed * t,
              c.speed / fs);
    }
    const Eigen::VectorXd same = est.Estimate();
    // The mean block is left out: the PID integrator settles it over ~15 s (k_I/k_p), far
    // beyond the run, and the MHAVC does not act on it.
    const Eigen::Index tail = same.size() - na;
    const double scale = same.tail(tail).cwiseAbs().maxCoeff();
    const double sim_vs_orbit = (r.measured - same).tail(tail).cwiseAbs().maxCoeff() / scale;
    const double sim_vs_hb = (r.measured - hb.Y_d).tail(tail).cwiseAbs().maxCoeff() / scale;
    std::cout << "[ achieved ] window ending " << r.time_s
              << " s: max |Y_sim - Y_orbit| / max = " << sim_vs_orbit
              << ", max |Y_sim - Y_d(HB)| / max = " << sim_vs_hb << "\n";
    EXPECT_LT(sim_vs_orbit, 1e-6);
    EXPECT_LT(sim_vs_hb, 5e-3);
  }
}

// The sampled MHAVC with the estimate T̂ = α T_yu and w_eff = 0: for a continuous input
// Λ = [T̂ᵀT̂]⁻¹T̂ᵀ(T̂ − T_yu) = (1 − 1/α) I on the inputs it moves, ρ = |1 − 1/α|. The input is
// held over each sample, so the loop the MHAVC acts on is T_yu Z (ZeroOrderHoldMap): Λ = I −
// Z/α, whose eigenvalues 1 − sinc(φ_k) e^{−iφ_k}/α (φ_k = kΩT_s/2) AnalyzeAvc of
// WithZeroOrderHold gives. In simulation the distance to that converged input, e_i = U_i − U_c,
// must shrink (α = 2) or grow (α = 0.4) by ρ per update. At 10 kHz it does to 0.2%; at the
// thesis's 1 kHz the hold's image at f_s − 2Ω (839.5 Hz) is sampled back onto 2Ω by the
// estimator (aliasing; no anti-aliasing filter in the loop), which the harmonic map cannot
// hold, and the rate is within 10%.
struct RateRun {
  double predicted{0}, continuous{0}, measured{0};
  std::vector<double> errors;
  double final_vibration{0}, pid_vibration{0};
};

RateRun RunWithScaledEstimate(double alpha, double sample_rate_Hz) {
  const Case& c = Thesis();
  const int nh = 2;
  const HarmonicResponse actual =
      ComputeHarmonicResponse(c.plant, Feedback(), c.imbalance, Tight(nh));
  HarmonicResponse estimate = actual;
  estimate.T_yu = alpha * actual.T_yu;
  const AvcWeights w{1.0, 0.0};
  AvcSimulationOptions o = Quiet(7.5);
  o.sample_rate_Hz = sample_rate_Hz;
  o.avc = true;
  o.avc_start_s = 1.0;
  o.update_period_s = 1.0;
  o.weights = w;
  const AvcSteadyState steady =
      AnalyzeAvc(WithZeroOrderHold(actual, 1 / o.sample_rate_Hz), estimate, w);
  AvcSimulation sim(MakeSimulatedLoop(c.forced, Feedback(), c.speed), o, estimate.T_yu, nh);
  AvcSimulationState s = sim.InitialState();
  s.x = PeriodicOrbitStart(sim.loop());
  AdvanceAvcSimulation(sim, &s);
  RateRun r;
  r.predicted = steady.spectral_radius;
  r.continuous = AnalyzeAvc(actual, estimate, w).spectral_radius;
  for (const AvcUpdateRecord& u : s.updates) r.errors.push_back((u.next - steady.U_c).norm());
  // The asymptotic rate: over the last three updates (the first ones mix the eigenvalues).
  const std::size_t n = r.errors.size();
  r.measured = std::pow(r.errors[n - 1] / r.errors[n - 4], 1.0 / 3);
  const int na = actual.num_axes;
  const Eigen::Index tail = actual.Y_d.size() - na;
  r.final_vibration = s.updates.back().measured.tail(tail).norm();
  r.pid_vibration = actual.Y_d.tail(tail).norm();
  return r;
}

TEST(AvcSimulation, ConvergesAndDivergesAtThePredictedRate) {
  for (double fs : {10000.0, 1000.0}) {
    for (double alpha : {2.0, 0.4}) {
      const RateRun r = RunWithScaledEstimate(alpha, fs);
      std::cout << "[ achieved ] f_s = " << fs << " Hz, alpha = " << alpha
                << ": rho(Lambda) with the hold " << r.predicted << " (continuous " << r.continuous
                << "), simulated rate per update " << r.measured << ", |U_i - U_c|:";
      for (double e : r.errors) std::cout << " " << e;
      std::cout << "; |Y| last window / PID " << r.final_vibration / r.pid_vibration << "\n";
      EXPECT_NEAR(r.continuous, std::abs(1 - 1 / alpha), 1e-9);
      EXPECT_NEAR(r.measured, r.predicted, (fs > 5000 ? 0.02 : 0.1) * r.predicted);
      if (alpha > 1) {
        EXPECT_LT(r.errors.back(), 0.05 * r.errors.front());
        EXPECT_LT(r.final_vibration, 0.1 * r.pid_vibration);
      } else {
        EXPECT_GT(r.errors.back(), 5 * r.errors.front());
      }
    }
  }
}

// Eq. 7.16 as the rig does it: random harmonic inputs injected into the levitated standstill
// loop (no gyroscopic terms, harmonics at 4815 RPM), the responses estimated by the sampled
// estimator, T̂ by batch least squares — against the harmonic balance's T_yu of the same loop
// (with the zero-order hold, WithZeroOrderHold).
TEST(AvcSimulation, BatchIdentificationRecoversTheStandstillTransferMatrix) {
  const double speed = 4815 * units::kRpmToRadPerS;
  DrivelineOperatingPoint p;
  DrivelinePeriodicPlant plant = Driveline().Plant(p, Driveline().Kinematics(p));
  plant.point.speed_rad_s = speed;  // the harmonics of the running speed
  const int nh = 1;
  const HarmonicResponse hb = ComputeHarmonicResponse(plant, Feedback(), {}, Tight(nh));
  ASSERT_TRUE(hb.status.ok);
  const int na = hb.num_axes, size = (2 * nh + 1) * na;
  AvcSimulationOptions o = Quiet(16.2);
  o.avc = true;
  o.avc_start_s = 0.5;
  o.update_period_s = 0.5;
  o.estimator_revolutions = 20;
  o.sample_rate_Hz = 10000;  // the rig's rate: the hold's image at f_s - Ω is far out
  std::mt19937_64 engine(11);
  std::normal_distribution<double> normal(0.0, 0.5);
  for (int i = 0; i < 40; ++i) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(size);
    for (int k = na; k < size; ++k) u(k) = normal(engine);  // harmonic 1 only: the PID
    o.prescribed_inputs.push_back(u);                       // integrator zeroes the mean
  }
  AvcSimulation sim(
      MakeSimulatedLoop(MakeForcedLoop(plant, Feedback(), {}, false), Feedback(), speed), o,
      Eigen::MatrixXd(), nh);
  AvcSimulationState s = sim.InitialState();
  AdvanceAvcSimulation(sim, &s);
  const int p_exp = static_cast<int>(s.updates.size());
  ASSERT_GE(p_exp, 30);
  Eigen::MatrixXd uu(2 * na, p_exp), yy(2 * na, p_exp);
  for (int i = 0; i < p_exp; ++i) {
    uu.col(i) = s.updates[i].input.tail(2 * na);
    yy.col(i) = s.updates[i].measured.tail(2 * na);
  }
  Eigen::VectorXd offset;
  const Eigen::MatrixXd th = IdentifyTransferMatrixWithOffset(uu, yy, &offset);
  const Eigen::MatrixXd ref =
      WithZeroOrderHold(hb, 1 / o.sample_rate_Hz).T_yu.bottomRightCorner(2 * na, 2 * na);
  const double err = (th - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
  const double without_hold =
      (th - hb.T_yu.bottomRightCorner(2 * na, 2 * na)).cwiseAbs().maxCoeff() /
      ref.cwiseAbs().maxCoeff();
  std::cout << "[ achieved ] " << p_exp << " experiments, " << sim.steps_per_sample()
            << " steps/sample: max |T_hat - T_yu Z| / max = " << err
            << " (against T_yu without the hold: " << without_hold << ")\n";
  EXPECT_LT(err, 1e-3);
}

TEST(AvcSimulation, ContactForceIsTheOneSidedSpringWithCoulombFriction) {
  const Case& c = Thesis();
  AvcSimulationOptions o = Quiet(0.1);
  o.contact.enabled = true;
  o.contact.stiffness_N_m = 2e7;
  o.contact.damping_N_s_m = 100;
  o.contact.friction_coefficient = 0.2;
  o.contact.journal_radius_m = 0.05;
  o.contact.slip_velocity_m_s = 1e-3;
  AvcSimulation sim(MakeSimulatedLoop(c.forced, Feedback(), c.speed), o, Eigen::MatrixXd(), 1);
  const double gap = sim.loop().ambs[0].amb.backup_gap_m;
  // Inside the gap: nothing.
  EXPECT_EQ(sim.ContactForce(0, {0.5 * gap, 0.0}, {1, 1}, c.speed).norm(), 0.0);
  // At 30 deg, 10 um deep, moving outwards at 1 mm/s, spinning at Ω: normal k δ + c ṙ inwards,
  // friction μ F_n against the surface's motion (−t̂ for positive spin, slip Ω R ≫ v_ε).
  const double a = units::kPi / 6, depth = 10e-6;
  const Eigen::Vector2d n(std::cos(a), std::sin(a)), t(-std::sin(a), std::cos(a));
  const Eigen::Vector2d f = sim.ContactForce(0, (gap + depth) * n, 1e-3 * n, c.speed);
  const double fn = 2e7 * depth + 100 * 1e-3;
  const Eigen::Vector2d ref = -fn * n - 0.2 * fn * t;
  EXPECT_LT((f - ref).norm(), 1e-9 * ref.norm()) << f.transpose() << " vs " << ref.transpose();
}

TEST(AvcSimulation, FourthOrderInTheStep) {
  const Case& c = Thesis();
  auto run = [&](int steps) {
    AvcSimulationOptions o = Quiet(0.02);
    o.steps_per_sample = steps;
    AvcSimulation sim(MakeSimulatedLoop(c.forced, Feedback(), c.speed), o, Eigen::MatrixXd(), 1);
    AvcSimulationState s = sim.InitialState();
    AdvanceAvcSimulation(sim, &s);
    return s.x;
  };
  const Eigen::VectorXd a = run(4), b = run(8), ref = run(64);
  const double ea = (a - ref).cwiseAbs().maxCoeff(), eb = (b - ref).cwiseAbs().maxCoeff();
  std::cout << "[ achieved ] error at 4 and 8 steps per sample: " << ea << ", " << eb << " (ratio "
            << ea / eb << ", 16 for order 4)\n";
  EXPECT_GT(ea / eb, 11.0);
  EXPECT_LT(ea / eb, 22.0);
}

TEST(AvcSimulation, ACheckpointResumesBitForBit) {
  const Case& c = Thesis();
  const HarmonicResponse hb = ComputeHarmonicResponse(c.plant, Feedback(), c.imbalance, Tight(1));
  AvcSimulationOptions o = Quiet(1.3);
  o.avc = true;
  o.avc_start_s = 0.4;
  o.update_period_s = 0.3;
  o.weights = {1.0, 1e-11};
  o.noise_std_m = 1e-7;
  AvcSimulation sim(MakeSimulatedLoop(c.forced, Feedback(), c.speed), o, hb.T_yu, 1);
  AvcSimulationState whole = sim.InitialState();
  AdvanceAvcSimulation(sim, &whole);
  AvcSimulationState part = sim.InitialState();
  EXPECT_FALSE(AdvanceAvcSimulation(sim, &part, 777));  // stops mid-window
  const std::string bytes = SerializeAvcSimulationState(part);
  AvcSimulationState resumed = DeserializeAvcSimulationState(bytes);
  EXPECT_TRUE(AdvanceAvcSimulation(sim, &resumed));
  EXPECT_EQ(resumed.x, whole.x);
  ASSERT_EQ(resumed.updates.size(), whole.updates.size());
  EXPECT_EQ(resumed.updates.back().next, whole.updates.back().next);
  EXPECT_EQ(resumed.history.time_s.size(), whole.history.time_s.size());
  EXPECT_THROW(DeserializeAvcSimulationState(bytes.substr(0, bytes.size() / 2)), InputError);
}

// The case as the avc_simulation study builds it (PrepareAvcSimulation: T̂ of the standstill
// plant at the running speed, w_eff = 10 µm²/A², n_h = 2) at the Figs. 4.18-4.21 point: the
// last window's harmonics equal the harmonic-balance prediction Y_c of Eq. 4.32 with the hold
// in T_yu, and the last input U_c. The 10 kHz case agrees to the estimator's leakage; at 1 kHz
// the hold's aliased image (see above) adds a few per cent.
TEST(AvcSimulation, ConvergedHarmonicsEqualTheHarmonicBalancePrediction) {
  for (double fs : {10000.0, 1000.0}) {
    AvcSimulationCase c;
    c.point = Thesis().plant.point;
    c.num_harmonics = 2;
    c.start_on_orbit = true;
    c.simulation = Quiet(9.5);
    c.simulation.sample_rate_Hz = fs;
    c.simulation.avc = true;
    c.simulation.avc_start_s = 1.0;
    c.simulation.update_period_s = 1.0;
    c.simulation.weights = {1.0, 1e-11};
    const PreparedAvcSimulation p = PrepareAvcSimulation(Driveline(), Feedback(), c);
    ASSERT_TRUE(p.predicted.has_value());
    AvcSimulationState s = p.simulation->InitialState();
    s.x = p.initial_state;
    AdvanceAvcSimulation(*p.simulation, &s);
    const int na = p.actual.num_axes;
    const Eigen::Index tail = p.actual.Y_d.size() - na;
    const AvcUpdateRecord& last = s.updates.back();
    const double y_err =
        (last.measured - p.predicted->Y_c).tail(tail).norm() / p.actual.Y_d.tail(tail).norm();
    const double u_err = (last.input - p.predicted->U_c).norm() / p.predicted->U_c.norm();
    const double u_cont =
        (last.input - p.predicted_continuous->U_c).norm() / p.predicted_continuous->U_c.norm();
    std::cout << "[ achieved ] f_s = " << fs << " Hz: rho " << p.predicted->spectral_radius
              << " (continuous " << p.predicted_continuous->spectral_radius
              << "); |Y_sim - Y_c| / |Y_d| = " << y_err << ", |Y_c| / |Y_d| = "
              << p.predicted->Y_c.tail(tail).norm() / p.actual.Y_d.tail(tail).norm()
              << "; |U_sim - U_c| / |U_c| = " << u_err << " (against the continuous U_c: " << u_cont
              << ")\n";
    ASSERT_TRUE(p.predicted->converges);
    EXPECT_LT(y_err, fs > 5000 ? 1e-4 : 5e-3);
    EXPECT_LT(u_err, fs > 5000 ? 1e-4 : 0.02);
  }
}

// SimulateConvergedAvc (the avc_* evaluators' time-domain check) at the Figs. 4.18-4.21 point,
// 8 updates: the final window's levels (n_h-harmonic projections of the simulated displacement,
// current and AMB force) against the harmonic balance of the same loop with the hold. At 10 kHz
// the hold's effect (against the continuous balance) is ~1e-3 and the simulation sits on the
// hold's prediction; at 1 kHz the vibration's hold effect is 2.7 % and the simulation follows
// the hold, not the continuous loop (the currents there carry a few per cent of aliased images).
// The stacked harmonics too: the force formed here from the actuator-plane orbit and the current
// against the balance's F_c = T_fu Z U_c + F_d; the current's part held over each sample integrated
// as a staircase (sampled at the steps' starts the stacks are 2.7 % off: the half-sample delay).
// What remains is the aliasing of the staircase's images through the PID's derivative path. The
// same case stopped after 2 updates is reported unconverged, with the reason; one update is
// refused.
TEST(AvcSimulation, SimulatedConvergedLevelsAreTheHarmonicBalanceWithTheHold) {
  struct Level {
    const char* name;
    double (*of)(const AvcLevelSet&);
  };
  const Level levels[] = {
      {"rms vibration", [](const AvcLevelSet& l) { return l.vibration.overall_rms; }},
      {"rms current", [](const AvcLevelSet& l) { return l.current.overall_rms; }},
      {"peak current", [](const AvcLevelSet& l) { return l.current.overall_peak; }},
      {"peak force ratio", [](const AvcLevelSet& l) { return l.force_ratio.overall_peak; }},
      {"coil voltage", [](const AvcLevelSet& l) { return l.coil_drive.overall_peak_voltage_V; }},
      {"motional voltage",
       [](const AvcLevelSet& l) { return l.coil_drive.overall_peak_motional_voltage_V; }},
  };
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  AvcSimulationCase c;
  c.point = Thesis().plant.point;
  c.num_harmonics = 2;
  c.start_on_orbit = true;
  c.simulation = Quiet(9.0);
  c.simulation.avc = true;
  c.simulation.avc_start_s = 1.0;
  c.simulation.update_period_s = 1.0;
  c.simulation.weights = {1.0, 1e-11};
  {
    c.simulation.sample_rate_Hz = 10000;
    // Relative: levels (the estimator's leakage and the aliased images of the staircase), the
    // stacked harmonics (each entry's share of those).
    constexpr double kWithHold = 1e-3, kStacks = 5e-3;
    const SimulatedAvcState r = SimulateConvergedAvc(Driveline(), Feedback(), c, 1e-3);
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_EQ(r.updates, 8);
    for (const Level& l : levels) {
      const double sim = l.of(r.simulated), hold = l.of(r.predicted),
                   cont = l.of(r.predicted_continuous);
      std::cout << "[ achieved ] 10 kHz, " << l.name << ": simulated " << sim << ", with the hold "
                << hold << " (" << rel(sim, hold) << "), continuous " << cont << " ("
                << rel(sim, cont) << "; the hold's effect " << rel(hold, cont) << ")\n";
      EXPECT_LT(rel(sim, hold), kWithHold) << l.name;
      // Hence against the continuous loop (the evaluators' values): within the hold's effect.
      EXPECT_LT(rel(sim, cont), rel(hold, cont) + kWithHold) << l.name;
    }
    std::cout << "[ achieved ] rho " << r.spectral_radius << " (continuous "
              << r.spectral_radius_continuous << "); " << r.message << "; raw sampled peak current "
              << r.peak_sampled_current_A << " A\n";
    const PreparedAvcSimulation p = PrepareAvcSimulation(Driveline(), Feedback(), c);
    const int na = p.actual.num_axes;
    const Eigen::Index tail = r.Y.size() - na;  // the sensor mean is the integrator's, 0
    EXPECT_LT((r.Y - p.predicted->Y_c).tail(tail).norm() / p.predicted->Y_c.norm(), kStacks);
    EXPECT_LT((r.I - p.predicted->I_c).norm() / p.predicted->I_c.norm(), kStacks);
    EXPECT_LT((r.F - p.predicted->F_c).norm() / p.predicted->F_c.norm(), kStacks);
    EXPECT_LT((r.X - p.predicted->X_c).norm() / p.predicted->X_c.norm(), kStacks);
  }
  {
    // 1 kHz: the hold moves the converged vibration by 2.7 %; the simulation follows the hold.
    c.simulation.sample_rate_Hz = 1000;
    const SimulatedAvcState r = SimulateConvergedAvc(Driveline(), Feedback(), c, 1e-3);
    ASSERT_TRUE(r.converged) << r.message;
    const double sim = r.simulated.vibration.overall_rms, hold = r.predicted.vibration.overall_rms,
                 cont = r.predicted_continuous.vibration.overall_rms;
    std::cout << "[ achieved ] 1 kHz, rms vibration: simulated " << sim << ", with the hold "
              << hold << " (" << rel(sim, hold) << "), continuous " << cont << " ("
              << rel(sim, cont) << ")\n";
    EXPECT_LT(rel(sim, hold), 1e-2);
    EXPECT_GT(rel(hold, cont), 2e-2);
    EXPECT_LT(rel(sim, hold), 0.25 * rel(sim, cont));
  }

  c.simulation.sample_rate_Hz = 10000;
  AvcSimulationCase early = c;
  early.simulation.duration_s = 3.0;  // updates at 1 s and 2 s
  const SimulatedAvcState u = SimulateConvergedAvc(Driveline(), Feedback(), early, 1e-3);
  std::cout << "[ achieved ] 2 updates: " << u.message << "\n";
  EXPECT_FALSE(u.converged);
  EXPECT_EQ(u.updates, 2);
  EXPECT_GT(u.input_change, 1e-3);
  EXPECT_NE(u.message.find("has not converged"), std::string::npos) << u.message;
  AvcSimulationCase one = c;
  one.simulation.duration_s = 2.0;
  EXPECT_THROW(SimulateConvergedAvc(Driveline(), Feedback(), one, 1e-3), InputError);
}

// A slow run-up (aligned, untorqued: the loop affine in Ω, the imbalance force ∝ Ω²) passes
// through the steady synchronous responses: the per-revolution peak displacement at a speed of
// the ramp equals the harmonic balance's steady peak at that speed (a loop rebuilt there, not
// the run-up loop's affine extrapolation), to the lag of a ramp of 150 RPM/s.
TEST(AvcSimulation, SlowRunUpPassesThroughTheSteadyResponses) {
  const double ref = 3000 * units::kRpmToRadPerS;
  const Eigen::VectorXcd imb =
      ModalSynchronousForce(Driveline(), ReferenceExcitation(Driveline().fe_model(), {}), ref);
  AvcSimulationOptions o = Quiet(3.0);
  o.speed_schedule = {{0.0, 2800 * units::kRpmToRadPerS},
                      {0.6, 2800 * units::kRpmToRadPerS},
                      {2.6, 3100 * units::kRpmToRadPerS}};
  AvcSimulation sim(MakeRunUpLoop(Driveline(), Feedback(), imb, ref), o, Eigen::MatrixXd(), 1);
  AvcSimulationState s = sim.InitialState();
  AdvanceAvcSimulation(sim, &s);
  for (double rpm : {2800.0, 2950.0, 3100.0}) {
    const double w = rpm * units::kRpmToRadPerS;
    DrivelineOperatingPoint p;
    p.speed_rad_s = w;
    const HarmonicResponse hb = ComputeHarmonicResponse(
        Driveline().Plant(p, Driveline().Kinematics(p)), Feedback(),
        ModalSynchronousForce(Driveline(), ReferenceExcitation(Driveline().fe_model(), {}), w),
        Tight(1));
    ASSERT_TRUE(hb.status.ok);
    const Eigen::VectorXd peak = Levels(hb.Y_d, hb.num_axes, 1).peak;
    // The revolution that ends nearest this speed (after the start-up transient).
    const RevolutionSummary* best = nullptr;
    for (const RevolutionSummary& r : s.revolutions)
      if (r.end_time_s > 0.5 &&
          (!best || std::abs(r.speed_rad_s - w) < std::abs(best->speed_rad_s - w)))
        best = &r;
    ASSERT_NE(best, nullptr);
    const double err =
        (best->peak_displacement_m - peak).cwiseAbs().maxCoeff() / peak.cwiseAbs().maxCoeff();
    std::cout << "[ achieved ] " << rpm << " RPM (revolution ending at "
              << best->speed_rad_s / units::kRpmToRadPerS << " RPM): max |peak_sim - peak_HB| / "
              << "max = " << err << "\n";
    EXPECT_LT(err, 0.01);  // the peak of 1 kHz samples is short of the true one by ~0.3%
  }
}

}  // namespace
}  // namespace design::robust

namespace design::robust {
namespace {

// The sampled feedback (the rig's digital loop: the controller's command held over each
// sample) on the aligned, untorqued loop, which is LTI: per sample x_{k+1} = Φ x_k with
// Φ = e^{FT} + Γ C_c, F = E⁻¹(A − B_u C_c), Γ = ∫₀ᵀ e^{Fs} ds E⁻¹B_u, from one exponential of the
// augmented matrix [F, E⁻¹B_u; 0, 0] (floquet::Expm) — the exact zero-order-hold
// discretisation, independent of the integrator. The simulated state after k samples equals
// Φᵏ x_0, and ρ(Φ) says at which rates the Table 4.5 PID, designed analog, survives sampling.
TEST(AvcSimulation, SampledFeedbackIsTheExactHoldDiscretisation) {
  const Case c = MakeCase(4815, 0, 0);
  ASSERT_TRUE(c.forced.system.A.IsConstant());
  const control::ClosedLoop& p = c.forced.ports;
  const int n = c.forced.system.num_states();
  const Eigen::MatrixXd e = c.forced.system.E->mean, a = c.forced.system.A.mean;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(e);
  for (double fs : {10000.0, 5000.0, 2000.0}) {
    const double ts = 1 / fs;
    const int na = p.layout.num_axes;
    Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + na, n + na);
    aug.topLeftCorner(n, n) = lu.solve(a - p.B_u * p.C_c);
    aug.topRightCorner(n, na) = lu.solve(p.B_u);
    Eigen::MatrixXd ex(n + na, n + na);
    floquet::ExpmWorkspace ws(n + na);
    floquet::Expm(ts * aug, &ws, ex);
    const Eigen::MatrixXd phi = ex.topLeftCorner(n, n) + ex.topRightCorner(n, na) * p.C_c;
    const double rho = phi.eigenvalues().cwiseAbs().maxCoeff();
    // Unstable rates grow by ρ per sample: compare over fewer samples there.
    const int samples = rho < 1 ? 300 : 30;
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
    x0.head(p.layout.num_dofs) = 1e-5 * Eigen::VectorXd::Ones(p.layout.num_dofs);
    Eigen::VectorXd ref = x0;
    for (int k = 0; k < samples; ++k) ref = phi * ref;
    auto error = [&](int steps, int* used) {
      AvcSimulationOptions o = Quiet(samples / fs);
      o.sample_rate_Hz = fs;
      o.sampled_feedback = true;
      o.steps_per_sample = steps;
      SimulatedLoop loop = MakeSimulatedLoop(c.forced, Feedback(), c.speed);
      loop.forcing.setZero();  // the free response
      AvcSimulation sim(std::move(loop), o, Eigen::MatrixXd(), 1);
      AvcSimulationState s = sim.InitialState();
      s.x = x0;
      AdvanceAvcSimulation(sim, &s);
      *used = sim.steps_per_sample();
      return (s.x - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
    };
    int automatic = 0, finer = 0;
    const double err = error(0, &automatic);
    const double err4 = error(4 * automatic, &finer);
    std::cout << "[ achieved ] f_s = " << fs << " Hz: rho(Phi) = " << rho << " ("
              << (rho < 1 ? "stable" : "unstable") << " sampled); max |x_sim - Phi^k x0| / max "
              << "after " << samples << " samples: " << err << " (" << automatic
              << " steps/sample), " << err4 << " (" << finer << ")\n";
    // The library's ρ(Φ) (SampledFeedbackSpectralRadius, the study's warning) is this Φ's, whose
    // powers the simulation follows (below).
    SimulatedLoop l = MakeSimulatedLoop(c.forced, Feedback(), c.speed);
    EXPECT_NEAR(SampledFeedbackSpectralRadius(l, ts), rho, 1e-9 * rho);
    // The integrator converges to the exact discretisation at its order (4: ratio 256).
    EXPECT_LT(err4, err / 50);
    if (rho < 1) {
      EXPECT_LT(err, 1e-5);
    } else {
      EXPECT_LT(err4, 1e-4);  // ρ^30 ≥ 1e8 amplifies the step error
    }
  }
}

}  // namespace
}  // namespace design::robust

namespace design::robust {
namespace {

// A second, external reference integrator: Octave's ode45 (adaptive Dormand–Prince, rtol
// 1e-10; it takes steps small enough for the stiff AMB poles) on E(θ) ẋ = A(θ) x + f(θ) written
// out from the Fourier coefficients in an Octave script — sharing nothing with the simulator but
// the loop's coefficients: the start-up transient from rest over 10 ms. (Octave 7's ode15s, its
// IDA-based stiff solver, fails its first error test on this problem at any tolerance tried.)
// Skipped when octave-cli is absent.
TEST(AvcSimulation, MatchesOctaveOde45) {
  if (std::system("command -v octave-cli >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "octave-cli not found";
  }
  const Case& c = Thesis();
  const double duration = 0.01;
  AvcSimulation sim(MakeSimulatedLoop(c.forced, Feedback(), c.speed), Quiet(duration),
                    Eigen::MatrixXd(), 1);
  AvcSimulationState s = sim.InitialState();
  AdvanceAvcSimulation(sim, &s);

  const std::string dir = ::testing::TempDir() + "avc_octave_" + std::to_string(getpid()) + "/";
  std::filesystem::create_directories(dir);
  const Eigen::IOFormat full(Eigen::FullPrecision, Eigen::DontAlignCols, " ", "\n");
  auto write = [&](const std::string& name, const Eigen::MatrixXd& m) {
    std::ofstream(dir + name) << m.format(full) << "\n";
  };
  const floquet::FourierMatrix& e = *c.forced.system.E;
  const floquet::FourierMatrix& a = c.forced.system.A;
  const int n = sim.num_states();
  auto dense = [&](const Eigen::MatrixXd& m) { return m.size() ? m : Eigen::MatrixXd::Zero(n, n); };
  write("E0.txt", e.mean);
  write("A0.txt", a.mean);
  for (const auto* fm : {&e, &a}) {
    const std::string tag = fm == &e ? "E" : "A";
    for (std::size_t k = 0; k < fm->harmonics.size(); ++k) {
      const std::string i = std::to_string(k + 1);
      write(tag + "s" + i + ".txt", dense(fm->harmonics[k].sine));
      write(tag + "c" + i + ".txt", dense(fm->harmonics[k].cosine));
    }
  }
  write("Fr.txt", c.forced.forcing.real());
  write("Fi.txt", c.forced.forcing.imag());
  std::ostringstream script;
  script.precision(17);
  script << "1;\nfunction dx = rhs(t, x, W, E0, A0, F, d)\n ph = 2*W*t;\n E = E0; A = A0;\n"
         << "%TERMS%\n f = real(F(:,1));\n for k = 2:columns(F)\n"
         << "  f = f + 2*real(F(:,k)*exp(1i*(k-1)*W*t));\n end\n dx = E \\ (A*x + f);\nend\n";
  std::string text = script.str();
  // The harmonic matrices are read once, into a cell passed to rhs.
  std::ostringstream load, body;
  int count = 0;
  for (const auto* fm : {&e, &a}) {
    const std::string tag = fm == &e ? "E" : "A";
    for (std::size_t k = 0; k < fm->harmonics.size(); ++k, ++count) {
      const std::string i = std::to_string(k + 1);
      load << "d{" << count + 1 << "} = {" << fm->harmonics[k].order << ", dlmread('" << dir << tag
           << "s" << i << ".txt'), dlmread('" << dir << tag << "c" << i << ".txt'), '" << tag
           << "'};\n";
    }
  }
  body << " for j = 1:numel(d)\n  h = d{j}; m = sin(h{1}*ph)*h{2} + cos(h{1}*ph)*h{3};\n"
       << "  if h{4} == 'E', E = E + m; else A = A + m; end\n end";
  text.replace(text.find("%TERMS%"), 7, body.str());
  std::ostringstream main;
  main.precision(17);
  main << text << "d = {};\n"
       << load.str() << "E0 = dlmread('" << dir << "E0.txt'); A0 = dlmread('" << dir
       << "A0.txt');\nF = dlmread('" << dir << "Fr.txt') + 1i*dlmread('" << dir << "Fi.txt');\n"
       << "W = " << c.speed << ";\nopts = odeset('RelTol', 1e-10, 'AbsTol', 1e-16);\n"
       << "[t, X] = ode45(@(t, x) rhs(t, x, W, E0, A0, F, d), [0 " << duration << "], zeros(" << n
       << ", 1), opts);\nprintf('RESULT'); printf(' %.17g', X(end, :)); printf('\\n');\n";
  const std::string path = dir + "avc_reference.m";  // not run.m: that shadows Octave's run
  std::ofstream(path) << main.str();
  FILE* pipe = popen(("octave-cli -q --no-window-system " + path + " 2>&1").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[1 << 16];
  std::string out;
  while (fgets(buf, sizeof buf, pipe)) out += buf;
  pclose(pipe);
  if (!std::getenv("KEEP")) std::filesystem::remove_all(dir);
  const std::size_t at = out.find("RESULT");
  ASSERT_NE(at, std::string::npos) << out.substr(0, 2000);
  std::istringstream is(out.substr(at + 6));
  Eigen::VectorXd ref(n);
  for (int k = 0; k < n; ++k) is >> ref(k);
  const double err = (s.x - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
  std::cout << "[ achieved ] max |x_ETDRK4 - x_ode45| / max after " << duration
            << " s from rest = " << err << "\n";
  EXPECT_LT(err, 1e-6);
}

}  // namespace
}  // namespace design::robust
