// The Ch. 3 two-segment driveline (design/robust/two_segment_driveline.h) against independent
// references: closed forms of the modal model (Eq. 3.22-3.27 and the Jeffcott whirl threshold),
// the LTI limit, the combination speeds of Eq. 3.31, a time-domain integration written here, and
// the Dormand-Prince reference integrator of design::floquet.

#include "design/robust/two_segment_driveline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numeric>
#include <random>

namespace design::robust {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

void Achieved(const std::string& what, double value) {
  std::printf("[ achieved ] %s: %.3e\n", what.c_str(), value);
}

TwoSegmentModalModel Thesis(double cd = 0.0) {
  TwoSegmentDrivelineParameters p;
  p.damper_coefficient = cd;
  return BuildTwoSegmentModalModel(p);
}

floquet::FloquetOptions Options() {
  floquet::FloquetOptions o;
  o.multiplier_tolerance = 1e-8;
  return o;
}

// ∫_0^1 f by Gauss–Legendre (20 points on 10 sub-intervals): an independent quadrature of the
// mode-shape integrals.
template <typename F>
double Integrate(F f, double a, double b) {
  static const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                              0.8611363115940526};
  static const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                              0.3478548451374538};
  double sum = 0;
  const int parts = 20;
  for (int k = 0; k < parts; ++k) {
    const double lo = a + (b - a) * k / parts, hi = a + (b - a) * (k + 1) / parts;
    for (int i = 0; i < 4; ++i)
      sum += 0.5 * (hi - lo) * w[i] * f(0.5 * (lo + hi) + 0.5 * (hi - lo) * x[i]);
  }
  return sum;
}

TEST(TwoSegmentModel, ModalMatricesAreTheEnergyIntegralsOfTheAssumedModes) {
  const TwoSegmentModalModel m = Thesis(0.003);
  const double eps = 0.012, eps2 = eps * eps, nu = 0.3;
  double worst = 0;
  for (int n = 1; n <= 2; ++n) {
    const double a = n * kPi;
    // T = ½∫(v̇² + (ε²/16) v̇'²), V = ½∫ v''²/π⁴ (Rayleigh beam, EI/(m L⁴ Ω_ND²) = 1/π⁴).
    const double mass = Integrate(
        [&](double x) {
          return std::pow(std::sin(a * x), 2) + eps2 / 16 * std::pow(a * std::cos(a * x), 2);
        },
        0, 1);
    const double stiff =
        Integrate([&](double x) { return std::pow(a * a * std::sin(a * x), 2); }, 0, 1) /
        std::pow(kPi, 4);
    const double gyro =
        Integrate([&](double x) { return eps2 / 8 * std::pow(a * std::cos(a * x), 2); }, 0, 1);
    for (int shaft = 1; shaft <= 2; ++shaft) {
      for (int plane = 0; plane < 2; ++plane) {
        const int i = m.BendingIndex(plane, shaft, n);
        worst = std::max(worst, std::abs(m.mass(i, i) - mass) / mass);
        worst = std::max(worst, std::abs(m.stiffness(i, i) - stiff) / stiff);
        // Damper at mid-span: (c_d/2) sin²(nπ/2).
        EXPECT_NEAR(m.external_damping(i, i), 0.5 * 0.003 * std::pow(std::sin(a / 2), 2), 1e-15);
      }
      const int v = m.BendingIndex(0, shaft, n), w = m.BendingIndex(1, shaft, n);
      worst = std::max(worst, std::abs(m.gyroscopic_per_speed(v, w) - gyro) / gyro);
      EXPECT_EQ(m.gyroscopic_per_speed(w, v), -m.gyroscopic_per_speed(v, w));
      EXPECT_EQ(m.circulatory_per_speed(w, v), -m.internal_damping(v, v));
    }
  }
  // Torsion: φ = x̄/2 on [0, 2]: ∫(ε²/8)φ² = ε²/12; GJ/(m L⁴ Ω²) ∫ φ'² = 1/(2π⁴(1+υ)).
  const int t = m.TorsionIndex();
  const double jt = Integrate([&](double x) { return eps2 / 8 * x * x / 4; }, 0, 2);
  worst = std::max(worst, std::abs(m.mass(t, t) - jt) / jt);
  const double kt = Integrate([&](double) { return 0.25; }, 0, 2) / (std::pow(kPi, 4) * (1 + nu));
  worst = std::max(worst, std::abs(m.stiffness(t, t) - kt) / kt);
  Achieved("modal matrices vs quadrature (relative)", worst);
  EXPECT_LT(worst, 1e-12);
  // Eq. 3.23-3.24 and Sec. 3.3: f1 ≈ 1, f2 ≈ 4, f_φ = 0.125 for µ = 0.253.
  EXPECT_NEAR(m.bending_frequency_1, 1.0 / std::sqrt(1 + kPi * kPi * eps2 / 16), 1e-15);
  EXPECT_NEAR(m.bending_frequency_2, 4.0 / std::sqrt(1 + kPi * kPi * eps2 / 4), 1e-14);
  EXPECT_NEAR(m.torsion_frequency, 0.125, 1e-3);
  EXPECT_NEAR(m.max_torque, 2 * 2.7e-3 / (std::pow(kPi, 4) * eps * (1 + nu)), 1e-18);
}

TEST(TwoSegmentModel, CouplingMapIsTheModeSlopesAtTheShaftEndsAndTheHalfTwists) {
  const TwoSegmentModalModel m = Thesis();
  double worst = 0;
  const double h = 1e-6;
  for (int n = 1; n <= 2; ++n) {
    // One-sided finite differences of sin(nπx̄) at x̄ = 0 and 1 (second order).
    const double start = (-3 * 0 + 4 * std::sin(n * kPi * h) - std::sin(2 * n * kPi * h)) / (2 * h);
    const double end = (3 * std::sin(n * kPi) - 4 * std::sin(n * kPi * (1 - h)) +
                        std::sin(n * kPi * (1 - 2 * h))) /
                       (2 * h);
    for (int plane = 0; plane < 2; ++plane) {
      const auto sp = plane == 0 ? coupling::SlopePlane::kV : coupling::SlopePlane::kW;
      using coupling::JointSide;
      using coupling::SlopeIndex;
      worst = std::max(worst, std::abs(m.coupling_from_modal(SlopeIndex(0, JointSide::kOutput, sp),
                                                             m.BendingIndex(plane, 1, n)) -
                                       start));
      worst = std::max(worst, std::abs(m.coupling_from_modal(SlopeIndex(1, JointSide::kInput, sp),
                                                             m.BendingIndex(plane, 1, n)) -
                                       end));
      worst = std::max(worst, std::abs(m.coupling_from_modal(SlopeIndex(1, JointSide::kOutput, sp),
                                                             m.BendingIndex(plane, 2, n)) -
                                       start));
      worst = std::max(worst, std::abs(m.coupling_from_modal(SlopeIndex(2, JointSide::kInput, sp),
                                                             m.BendingIndex(plane, 2, n)) -
                                       end));
    }
  }
  Achieved("S slopes vs finite differences of the mode shapes", worst);
  EXPECT_LT(worst, 1e-8);
  // Rigid input and output shafts: no coordinate of theirs is touched; twists ½ η_φ each.
  EXPECT_EQ(m.coupling_from_modal.row(coupling::TwistIndex(0)).norm(), 0.0);
  EXPECT_EQ(m.coupling_from_modal.row(coupling::TwistIndex(3)).norm(), 0.0);
  EXPECT_EQ(m.coupling_from_modal(coupling::TwistIndex(1), m.TorsionIndex()), 0.5);
  EXPECT_EQ(m.coupling_from_modal(coupling::TwistIndex(2), m.TorsionIndex()), 0.5);
}

TEST(TwoSegmentModel, StaticWindupIsTorqueOverStiffnessAndLags) {
  const TwoSegmentModalModel m = Thesis();
  const double tau = m.max_torque;
  const double aligned = TwoSegmentStaticWindup(m, MakeTwoSegmentChain(m, 0.0), tau);
  EXPECT_NEAR(aligned, -tau / m.torsion_stiffness, 1e-14);  // Eq. 3.6, 3.23: φ_s = τ/k_φ
  // ≈ 0.9 rad at τ_max: 4 ε_shear/ε, the twist of a 2L shaft at the yield strain.
  EXPECT_NEAR(std::abs(aligned), 4 * 2.7e-3 / 0.012, 1e-12);
  // Misaligned: the mean of ∂φ_L/∂η_φ differs from 1 only at O(δ⁴).
  const double delta = 8 * kDeg;
  const double bent = TwoSegmentStaticWindup(m, MakeTwoSegmentChain(m, delta), tau);
  Achieved("windup change at 8 deg (relative)", std::abs(bent / aligned - 1));
  EXPECT_LT(std::abs(bent / aligned - 1), std::pow(delta, 4));
}

// Closed-form roots of the nominal blocks: per bending mode the complex whirl equation
// m s² + (c_i + c_e − i ĝ f0) s + (k − i f0 c_i) = 0 (roots and their conjugates), and the
// torsion mode (µ + ε²/12) s² + c_φ s + k_φ = 0.
std::vector<std::complex<double>> ClosedFormNominalEigenvalues(const TwoSegmentModalModel& m,
                                                               double f0) {
  std::vector<std::complex<double>> out;
  const std::complex<double> i1(0, 1);
  for (int n = 1; n <= m.bending_modes; ++n) {
    const int v = m.BendingIndex(0, 1, n), w = m.BendingIndex(1, 1, n);
    const double mm = m.mass(v, v), k = m.stiffness(v, v), ci = m.internal_damping(v, v),
                 ce = m.external_damping(v, v), g = m.gyroscopic_per_speed(v, w);
    const std::complex<double> b = ci + ce - i1 * g * f0, c = k - i1 * f0 * ci;
    const std::complex<double> d = std::sqrt(b * b - 4.0 * mm * c);
    for (const auto& s : {(-b + d) / (2 * mm), (-b - d) / (2 * mm)}) {
      for (int twice = 0; twice < 2; ++twice) {  // both shafts
        out.push_back(s);
        out.push_back(std::conj(s));
      }
    }
  }
  const int t = m.TorsionIndex();
  const double mt = m.mass(t, t) + m.parameters.load_inertia;
  const std::complex<double> d = std::sqrt(std::complex<double>(
      m.internal_damping(t, t) * m.internal_damping(t, t) - 4 * mt * m.stiffness(t, t)));
  out.push_back((-m.internal_damping(t, t) + d) / (2 * mt));
  out.push_back((-m.internal_damping(t, t) - d) / (2 * mt));
  return out;
}

TEST(TwoSegmentLti, AlignedTorqueFreeExponentsAreTheClosedFormNominalEigenvalues) {
  // Zero misalignment and torque: the NCV terms reduce to µ on η_φ and the system is LTI, so the
  // Floquet exponents are the closed-form block roots (real parts exactly; imaginary parts
  // modulo 2π/T). A tiny misalignment (1e-4 rad) makes the system periodic, so the monodromy
  // is integrated, and must still give the same real parts to O(δ²).
  for (double cd : {0.0, 0.003}) {
    const TwoSegmentModalModel m = Thesis(cd);
    for (double f0 : {0.7, 1.3, 2.2}) {
      std::vector<double> expected;
      for (const auto& s : ClosedFormNominalEigenvalues(m, f0)) expected.push_back(s.real());
      std::sort(expected.begin(), expected.end());
      for (double delta : {0.0, 1e-4}) {
        const TwoSegmentKinematics kin = ComputeTwoSegmentKinematics(m, delta, 0.0);
        const TwoSegmentPeriodicMatrices mats = AssembleTwoSegmentMatrices(m, kin, f0);
        if (delta == 0.0) {
          EXPECT_EQ(mats.mass.num_harmonics() + mats.damping.num_harmonics() +
                        mats.stiffness.num_harmonics(),
                    0);
        }
        TwoSegmentStabilityWorkspace ws;
        const floquet::FloquetResult r = AnalyzeTwoSegmentStability(m, kin, f0, Options(), &ws);
        ASSERT_EQ(r.status, floquet::FloquetStatus::kConverged) << r.message;
        std::vector<double> got;
        for (const auto& mu : r.multipliers) got.push_back(mu.exponent_per_s.real());
        std::sort(got.begin(), got.end());
        ASSERT_EQ(got.size(), expected.size());
        double worst = 0;
        for (std::size_t i = 0; i < got.size(); ++i)
          worst = std::max(worst, std::abs(got[i] - expected[i]));
        Achieved("Re exponents vs closed form, cd=" + std::to_string(cd) +
                     " f0=" + std::to_string(f0) + " delta=" + std::to_string(delta),
                 worst);
        EXPECT_LT(worst, delta == 0.0 ? 1e-12 : 1e-7);
      }
      // The nominal state matrix gives the same spectrum (checks NominalStateMatrix too).
      const Eigen::EigenSolver<Eigen::MatrixXd> es(NominalStateMatrix(m, f0));
      std::vector<double> eig;
      for (int i = 0; i < es.eigenvalues().size(); ++i) eig.push_back(es.eigenvalues()(i).real());
      std::sort(eig.begin(), eig.end());
      for (std::size_t i = 0; i < eig.size(); ++i) EXPECT_NEAR(eig[i], expected[i], 1e-12);
    }
  }
}

TEST(TwoSegmentWhirl, OnsetMatchesTheClosedFormAndTheThesis) {
  double worst = 0;
  for (double cd : {0.0, 0.0005, 0.003, 0.004, 0.008}) {
    const TwoSegmentModalModel m = Thesis(cd);
    const double numeric = NominalWhirlSpeed(m, 1, 6.0);
    const double closed = ClosedFormWhirlSpeed(m, 1);
    worst = std::max(worst, std::abs(numeric - closed));
    // The damper sits at the node of mode 2: its whirl speed does not move.
    EXPECT_NEAR(NominalWhirlSpeed(m, 2, 6.0), ClosedFormWhirlSpeed(Thesis(0.0), 2), 1e-8);
    // Overall whirl speed f_w = min(f_w1, f_w2) (Eq. 3.27).
    EXPECT_NEAR(NominalWhirlSpeed(m, 0, 6.0), std::min(closed, ClosedFormWhirlSpeed(m, 2)), 1e-8);
    // Thesis Eq. 3.27 and the captions of Figs. 3.3-3.4: f_w = 1, 1.125, 1.75, 2, 3 (the
    // thesis's f1 = 1; ε corrections are O(ε²) ≈ 1e-4).
    EXPECT_NEAR(numeric, 1.0 + cd / (2 * 0.002), 1e-3) << "cd = " << cd;
  }
  Achieved("whirl onset bisection vs closed form", worst);
  EXPECT_LT(worst, 1e-8);
  // Floquet at a tiny misalignment (periodic, integrated) on both sides of the c_d = 0.003 onset.
  const TwoSegmentModalModel m = Thesis(0.003);
  const double onset = ClosedFormWhirlSpeed(m, 1);
  const TwoSegmentKinematics kin = ComputeTwoSegmentKinematics(m, 1e-4, 0.0);
  TwoSegmentStabilityWorkspace ws;
  EXPECT_EQ(AnalyzeTwoSegmentStability(m, kin, onset * 0.995, Options(), &ws).verdict,
            floquet::Verdict::kStable);
  EXPECT_EQ(AnalyzeTwoSegmentStability(m, kin, onset * 1.005, Options(), &ws).verdict,
            floquet::Verdict::kUnstable);
}

// Unstable interval of a scan, [first, last] unstable speed (NaN if none).
std::pair<double, double> UnstableInterval(const TwoSegmentModalModel& m,
                                           const TwoSegmentKinematics& kin, double lo, double hi,
                                           int points) {
  TwoSegmentStabilityWorkspace ws;
  double first = std::nan(""), last = std::nan("");
  for (int i = 0; i < points; ++i) {
    const double f0 = lo + (hi - lo) * i / (points - 1);
    const auto r = AnalyzeTwoSegmentStability(m, kin, f0, Options(), &ws, 1e-9);
    if (r.verdict == floquet::Verdict::kUnstable) {
      if (std::isnan(first)) first = f0;
      last = f0;
    }
  }
  return {first, last};
}

TEST(TwoSegmentZones, TorsionBendingZoneIsBornAtTheCombinationSpeedAndWidensWithMisalignment) {
  // Eq. 3.31/3.33: the first torsion–bending zone at 2 f0 = f_φ + f1. With light damping
  // (ζ = 1e-4, no damper) and 0.5° it is a sliver around the predicted speed; its width grows
  // roughly linearly with δ (the torsion–bending terms of M_Δ = µ g gᵀ are first order in δ).
  TwoSegmentDrivelineParameters p;
  p.bending_damping_ratio = p.torsion_damping_ratio = 1e-4;
  const TwoSegmentModalModel m = BuildTwoSegmentModalModel(p);
  double predicted = 0;
  for (const auto& c : NominalCombinationSpeeds(m, 0.5, 0.6, 1, false)) {
    if (c.label == "(f1_fw + f_phi)/2") predicted = c.speed;
  }
  ASSERT_GT(predicted, 0.0);
  EXPECT_NEAR(predicted, (m.torsion_frequency + m.bending_frequency_1) / 2, 2e-4);
  const auto z =
      UnstableInterval(m, ComputeTwoSegmentKinematics(m, 0.5 * kDeg, 0.0), 0.555, 0.570, 151);
  ASSERT_FALSE(std::isnan(z.first));
  const double centre = 0.5 * (z.first + z.second);
  Achieved("zone centre - combination speed at 0.5 deg", centre - predicted);
  EXPECT_NEAR(centre, predicted, 5e-4);
  EXPECT_LT(z.second - z.first, 2e-3);
  // Widths at 2° and 4° with the thesis damping (no damper): growing with δ.
  const TwoSegmentModalModel t = Thesis(0.0);
  const auto z2 =
      UnstableInterval(t, ComputeTwoSegmentKinematics(t, 2 * kDeg, 0.0), 0.55, 0.575, 101);
  const auto z4 =
      UnstableInterval(t, ComputeTwoSegmentKinematics(t, 4 * kDeg, 0.0), 0.55, 0.575, 101);
  ASSERT_FALSE(std::isnan(z2.first));
  ASSERT_FALSE(std::isnan(z4.first));
  EXPECT_GT(z4.second - z4.first, 1.5 * (z2.second - z2.first));
  EXPECT_LT(z4.first, predicted);
  EXPECT_GT(z4.second, predicted);
}

TEST(TwoSegmentZones, TorqueAloneGivesBendingButNoTorsionBendingZones) {
  // Aligned, τ = τ_max (Fig. 3.6, Sec. 3.3.4): the joint Hessian's slope products make K_Γ
  // periodic, so bending–bending zones open near f0 = f1; torsion decouples from bending
  // exactly (∂²f/∂τ∂slope vanishes at zero slopes), so no torsion–bending zone.
  const TwoSegmentModalModel m = Thesis(0.02);
  const TwoSegmentKinematics kin = ComputeTwoSegmentKinematics(m, 0.0, m.max_torque);
  const TwoSegmentPeriodicMatrices mats = AssembleTwoSegmentMatrices(m, kin, 1.0);
  ASSERT_GE(mats.stiffness.num_harmonics(), 1);
  const int t = m.TorsionIndex();
  double coupling = 0, bending = 0;
  for (int h = 1; h <= mats.stiffness.num_harmonics(); ++h) {
    for (const Eigen::MatrixXd* c : {&mats.stiffness.cos(h), &mats.stiffness.sin(h)}) {
      coupling = std::max(coupling, c->row(t).head(t).cwiseAbs().maxCoeff());
      coupling = std::max(coupling, c->col(t).head(t).cwiseAbs().maxCoeff());
      bending = std::max(bending, c->topLeftCorner(t, t).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_GT(bending, 1e-3);
  EXPECT_LT(coupling, 1e-14 * bending);
  const auto bb = UnstableInterval(m, kin, 0.9, 1.1, 81);
  ASSERT_FALSE(std::isnan(bb.first));
  EXPECT_LT(bb.first, 1.0);
  const auto tb = UnstableInterval(m, kin, 0.55, 0.575, 26);
  EXPECT_TRUE(std::isnan(tb.first));
}

TEST(TwoSegmentSpeedAxis, RefinementFindsAZoneTheUniformGridMisses) {
  TwoSegmentDrivelineParameters p;
  p.bending_damping_ratio = p.torsion_damping_ratio = 1e-4;
  const TwoSegmentModalModel m = BuildTwoSegmentModalModel(p);
  SpeedAxisOptions o;
  o.min_speed = 0.5;
  o.max_speed = 0.6;
  o.uniform_points = 11;
  o.max_harmonic = 1;
  o.include_difference = false;
  o.cluster_half_width = 0.01;
  o.cluster_points_per_side = 8;
  std::vector<CombinationSpeed> centres;
  const std::vector<double> refined = BuildSpeedAxis({m}, o, &centres);
  EXPECT_EQ(refined, BuildSpeedAxis({m}, o));  // deterministic
  ASSERT_FALSE(centres.empty());
  for (const auto& c : centres) {
    if (c.speed < o.min_speed || c.speed > o.max_speed) continue;
    EXPECT_NE(std::find(refined.begin(), refined.end(), c.speed), refined.end()) << c.label;
  }
  SpeedAxisOptions u = o;
  u.refine = false;
  const std::vector<double> uniform = BuildSpeedAxis({m}, u);
  EXPECT_EQ(uniform.size(), 11u);
  const TwoSegmentKinematics kin = ComputeTwoSegmentKinematics(m, 0.5 * kDeg, 0.0);
  TwoSegmentStabilityWorkspace ws;
  auto unstable_count = [&](const std::vector<double>& axis) {
    int n = 0;
    for (double f0 : axis) {
      n += AnalyzeTwoSegmentStability(m, kin, f0, Options(), &ws, 1e-9).verdict ==
           floquet::Verdict::kUnstable;
    }
    return n;
  };
  EXPECT_EQ(unstable_count(uniform), 0);
  EXPECT_GE(unstable_count(refined), 1);
}

// M(θ)q̈ + C(θ)q̇ + K(θ)q = 0 integrated by classical RK4 written here (θ = f0 t), the matrices
// evaluated from their Fourier series at every stage; returns the growth rate fitted by least
// squares to ln‖x‖ at the stroboscopic times of the second half of the run.
double SimulatedGrowthRate(const TwoSegmentPeriodicMatrices& mats, int periods, int steps) {
  const int n = mats.mass.rows();
  const double period = kPi / mats.speed, h = period / steps;
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::VectorXd x(2 * n);
  for (int i = 0; i < 2 * n; ++i) x[i] = g(rng);
  auto rhs = [&](double t, const Eigen::VectorXd& y) {
    const double theta = mats.speed * t;
    const Eigen::MatrixXd mm = mats.mass.Evaluate(theta);
    const Eigen::VectorXd force =
        -(mats.damping.Evaluate(theta) * y.tail(n) + mats.stiffness.Evaluate(theta) * y.head(n));
    Eigen::VectorXd d(2 * n);
    d.head(n) = y.tail(n);
    d.tail(n) = mm.ldlt().solve(force);
    return d;
  };
  std::vector<double> ts, logs;
  double log_scale = 0;
  for (int p = 0; p < periods; ++p) {
    for (int s = 0; s < steps; ++s) {
      const double t = (p * steps + s) * h;
      const Eigen::VectorXd k1 = rhs(t, x), k2 = rhs(t + h / 2, x + h / 2 * k1),
                            k3 = rhs(t + h / 2, x + h / 2 * k2), k4 = rhs(t + h, x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const double norm = x.norm();
    log_scale += std::log(norm);
    x /= norm;
    if (p >= periods / 2) {
      ts.push_back((p + 1) * period);
      logs.push_back(log_scale);
    }
  }
  const double tm = std::accumulate(ts.begin(), ts.end(), 0.0) / ts.size();
  const double lm = std::accumulate(logs.begin(), logs.end(), 0.0) / logs.size();
  double num = 0, den = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    num += (ts[i] - tm) * (logs[i] - lm);
    den += (ts[i] - tm) * (ts[i] - tm);
  }
  return num / den;
}

TEST(TwoSegmentTimeDomain, GrowthOnBothSidesOfAZoneBoundaryMatchesFloquet) {
  // The (f1 + f2)/4 bending–bending zone at 8° with c_d = 0.02 (whirl-free below f0 ≈ 4) has its
  // lower edge near f0 = 1.189: inside it grows, outside it decays at the torsion mode's rate.
  const TwoSegmentModalModel m = Thesis(0.02);
  const TwoSegmentKinematics kin = ComputeTwoSegmentKinematics(m, 8 * kDeg, 0.0);
  TwoSegmentStabilityWorkspace ws;
  for (double f0 : {1.17, 1.21}) {
    const auto r = AnalyzeTwoSegmentStability(m, kin, f0, Options(), &ws);
    const double simulated = SimulatedGrowthRate(AssembleTwoSegmentMatrices(m, kin, f0), 600, 64);
    Achieved("growth rate, simulated - Floquet, f0 = " + std::to_string(f0),
             simulated - r.max_real_exponent_per_s);
    if (f0 < 1.19) {
      EXPECT_EQ(r.verdict, floquet::Verdict::kStable);
      EXPECT_LT(simulated, 0.0);
    } else {
      EXPECT_EQ(r.verdict, floquet::Verdict::kUnstable);
      EXPECT_GT(simulated, 0.0);
    }
    EXPECT_NEAR(simulated, r.max_real_exponent_per_s,
                0.05 * std::abs(r.max_real_exponent_per_s) + 2e-5);
  }
}

TEST(TwoSegmentReference, CoarseMapAgreesWithDormandPrince) {
  // A coarse subset of the Fig. 3.3/3.4 maps (zone interiors, edges and stable points, with and
  // without torque) from the default exponential integrator and from the adaptive DOPRI5(4)
  // reference of design::floquet.
  const TwoSegmentModalModel m = Thesis(0.003);
  floquet::FloquetOptions dopri = Options();
  dopri.method = floquet::Method::kDormandPrince54;
  dopri.dopri.relative_tolerance = 1e-10;
  dopri.dopri.absolute_tolerance = 1e-12;
  double worst = 0;
  int mismatches = 0, unstable = 0, points = 0;
  for (double tau : {0.0, 0.5}) {
    for (double deg : {2.0, 8.0}) {
      const TwoSegmentKinematics kin =
          ComputeTwoSegmentKinematics(m, deg * kDeg, tau * m.max_torque);
      for (double f0 : {0.5625, 0.58, 1.0, 1.1, 1.25, 1.4}) {
        TwoSegmentStabilityWorkspace a, b;
        const auto ra = AnalyzeTwoSegmentStability(m, kin, f0, Options(), &a, 1e-9);
        const auto rb = AnalyzeTwoSegmentStability(m, kin, f0, dopri, &b, 1e-9);
        ASSERT_EQ(rb.status, floquet::FloquetStatus::kConverged) << rb.message;
        worst = std::max(worst, std::abs(ra.max_real_exponent_per_s - rb.max_real_exponent_per_s));
        mismatches += ra.verdict != rb.verdict;
        unstable += ra.verdict == floquet::Verdict::kUnstable;
        ++points;
      }
    }
  }
  Achieved("max |exponent difference| ETDRK4 vs DOPRI54 over " + std::to_string(points) + " points",
           worst);
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(unstable, 3);
  EXPECT_LT(unstable, points);
  EXPECT_LT(worst, 1e-7);
}

}  // namespace
}  // namespace design::robust
