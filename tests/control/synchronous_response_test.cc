// Steady synchronous AMB response and frequency placement on hand-built plants with closed forms:
//  - a rigid Jeffcott mass on one PID AMB (control axes at 45°): per-axis current, displacement
//    and force phasors against the scalar closed form, and Newton's law for the mass;
//  - the sweep's peak current and force (grid + critical speeds + golden section) against the
//    maximum of the closed form on a dense grid;
//  - frequency separation of two uncoupled PD-levitated masses (closed-form damped frequencies)
//    from the order lines over a band: separation, crossing inside the band, cap and damping
//    filters.

#include "design/control/synchronous_response.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "design/control/frequency_placement.h"

namespace design::control {
namespace {

using cd = std::complex<double>;
constexpr double kTwoPi = 6.28318530717958647692;

// Phasors against the scalar closed form: the same complex arithmetic in another arrangement.
constexpr double kPhasorTolerance = 1e-10;  // relative
// The sweep's golden-section peak against a dense maximisation of the closed form.
constexpr double kPeakTolerance = 1e-6;  // relative, on the peak value
// Damped frequencies from an eigenvalue solver vs sqrt(k/m − (c/2m)²).
constexpr double kSeparationTolerance = 1e-9;  // absolute, on the separation

// A rigid mass m (DOFs v, w) on one AMB at the mass, sensor collocated.
struct Jeffcott {
  double mass_kg{5.0};
  double kp{15000.0}, kd{2.0}, ki{1000.0};
  double unbalance_kg_m{1e-3};
  AmbOptions amb{};

  SecondOrderPlant Plant() const {
    SecondOrderPlant p;
    p.mass = mass_kg * Eigen::Matrix2d::Identity();
    p.damping = Eigen::Matrix2d::Zero();
    p.stiffness = Eigen::Matrix2d::Zero();
    return p;
  }
  AmbFeedback Feedback() const {
    AmbPlacement pl;
    pl.amb = amb;
    pl.actuator_rows = Eigen::Matrix2d::Identity();
    pl.sensor_rows = Eigen::Matrix2d::Identity();
    AxisControllerOptions c;
    c.pid.kp_A_m = kp;
    c.pid.kd_A_s_m = kd;
    c.pid.ki_A_m_s = ki;
    return UniformFeedback({pl}, c);
  }
  // Forward unbalance phasor (unbalance.h): F_v = U Ω², F_w = −i F_v.
  Eigen::VectorXcd Force(double w) const {
    Eigen::VectorXcd f(2);
    f << cd(unbalance_kg_m * w * w, 0.0), cd(0.0, -unbalance_kg_m * w * w);
    return f;
  }
  // Scalar closed form per control axis: x = f / (−mΩ² − k_x + k_i G(iΩ)),
  // G = k_p + i k_d Ω + k_I/(iΩ), i = −G x, F = k_x x + k_i i. |f_b| = U Ω² on both axes.
  void ClosedForm(double w, double* x, double* i, double* f) const {
    const AmbLinearization g = LinearizeAmb(amb);
    const cd gain = kp + cd(0, kd * w) + ki / cd(0, w);
    const cd xb = unbalance_kg_m * w * w /
                  (-mass_kg * w * w - g.position_stiffness_N_m + g.current_gain_N_A * gain);
    const cd ib = -gain * xb;
    *x = std::abs(xb);
    *i = std::abs(ib);
    *f = std::abs(g.position_stiffness_N_m * xb + g.current_gain_N_A * ib);
  }
};

TEST(SynchronousResponse, JeffcottPhasorsMatchTheClosedFormAndNewtonsLaw) {
  const Jeffcott j;
  double worst = 0.0;
  for (double w : {50.0, 400.0, 853.0, 1200.0}) {
    const AxisPhasors p = SynchronousAxisResponse(j.Plant(), j.Feedback(), j.Force(w), w);
    double x = 0, i = 0, f = 0;
    j.ClosedForm(w, &x, &i, &f);
    for (int a = 0; a < 2; ++a) {
      worst = std::max({worst, std::abs(std::abs(p.actuator_displacement_m[a]) - x) / x,
                        std::abs(std::abs(p.current_A[a]) - i) / i,
                        std::abs(std::abs(p.force_N[a]) - f) / f});
      EXPECT_NEAR(std::abs(p.sensor_displacement_m[a]), x, kPhasorTolerance * x);  // collocated
    }
    // Newton for the mass in (v, w): −mΩ² Q = Rᵀ F_b + F_imbalance.
    const double th = j.amb.control_axis_angle_rad;
    Eigen::Matrix2d r;
    r << std::cos(th), std::sin(th), -std::sin(th), std::cos(th);
    const Eigen::Vector2cd fb(p.force_N[0], p.force_N[1]);
    const Eigen::Vector2cd residual =
        -j.mass_kg * w * w * p.q - r.transpose().cast<cd>() * fb - j.Force(w);
    worst = std::max(worst, residual.norm() / j.Force(w).norm());
  }
  std::printf("[ achieved ] Jeffcott phasors: worst relative error %.2e\n", worst);
  EXPECT_LT(worst, kPhasorTolerance);
}

TEST(SynchronousResponse, SweepPeaksMatchTheDenseMaximumOfTheClosedForm) {
  const Jeffcott j;
  SynchronousSweepOptions o;
  o.speeds_rad_s = {0.0, 500.0, 1000.0, 1500.0};  // coarse: the peak must be found, not sampled
  o.uniform_points = 5;
  const SynchronousSweepResult r = SynchronousSweep([&](double) { return j.Plant(); }, j.Feedback(),
                                                    [&](double w) { return j.Force(w); }, o);
  ASSERT_TRUE(r.stable) << r.message;
  ASSERT_EQ(r.ambs.size(), 1u);
  // Dense closed form: 2e5 points over the interior bracket, plus the grid ends.
  double imax = 0, fmax = 0, wi = 0, wf = 0;
  for (int s = 0; s <= 200000; ++s) {
    const double w = 1e-3 + (1500.0 - 1e-3) * s / 200000.0;
    double x, i, f;
    j.ClosedForm(w, &x, &i, &f);
    if (i > imax) imax = i, wi = w;
    if (f > fmax) fmax = f, wf = w;
  }
  const AmbPeak& p = r.ambs[0];
  const double ei = std::abs(p.peak_current_A - imax) / imax;
  const double ef = std::abs(p.peak_force_N - fmax) / fmax;
  std::printf(
      "[ achieved ] sweep peaks: current %.6g A at %.2f rad/s (closed form %.6g at %.2f), "
      "rel. err %.1e; force %.6g N at %.2f (closed form %.6g at %.2f), rel. err %.1e; %zu "
      "speeds\n",
      p.peak_current_A, p.current_speed_rad_s, imax, wi, ei, p.peak_force_N, p.force_speed_rad_s,
      fmax, wf, ef, r.speeds_rad_s.size());
  EXPECT_LT(ei, kPeakTolerance);
  EXPECT_LT(ef, kPeakTolerance);
  // Limits of amb.h: min(i_bias, i_sat − i_bias) = 2.5 A and the 445 N capacity (Table 4.2).
  EXPECT_DOUBLE_EQ(p.current_limit_A, 2.5);
  EXPECT_DOUBLE_EQ(p.force_limit_N, 445.0);
  EXPECT_DOUBLE_EQ(p.current_ratio, p.peak_current_A / 2.5);
  EXPECT_DOUBLE_EQ(r.max_force_ratio, p.peak_force_N / 445.0);
}

// Two uncoupled masses, each on its own PD AMB (no integrator): per axis
// m s² + k_i k_d s + (k_i k_p − k_x) = 0, damped frequency sqrt(k/m − (c/2m)²).
struct TwoMasses {
  double m1{4.0}, m2{9.0};
  double kp{15000.0}, kd{1.0};
  SecondOrderPlant Plant() const {
    SecondOrderPlant p;
    p.mass = Eigen::Vector4d(m1, m1, m2, m2).asDiagonal();
    p.damping = Eigen::Matrix4d::Zero();
    p.stiffness = Eigen::Matrix4d::Zero();
    return p;
  }
  AmbFeedback Feedback(double kd_second) const {
    AmbPlacement a, b;
    a.actuator_rows = a.sensor_rows = Eigen::MatrixXd::Identity(4, 4).topRows(2);
    b.actuator_rows = b.sensor_rows = Eigen::MatrixXd::Identity(4, 4).bottomRows(2);
    AxisControllerOptions c;
    c.pid = {kp, kd, 0.0, 0.0};
    AmbFeedback fb = UniformFeedback({a, b}, c);
    c.pid.kd_A_s_m = kd_second;
    fb.axes[2] = fb.axes[3] = MakeAxisController(c);
    return fb;
  }
  static double Frequency(double m, double kp, double kd, bool* underdamped) {
    const AmbLinearization g = LinearizeAmb(AmbOptions{});
    const double k = g.current_gain_N_A * kp - g.position_stiffness_N_m;
    const double c = g.current_gain_N_A * kd;
    const double d = k / m - std::pow(c / (2 * m), 2);
    *underdamped = d > 0;
    return *underdamped ? std::sqrt(d) / kTwoPi : 0.0;
  }
};

// The closed-form separation of constant modes f from the band k·[f_lo, f_hi].
double BandSeparation(double f, int k, double f_lo, double f_hi) {
  if (f >= k * f_lo && f <= k * f_hi) return 0.0;
  return std::min(std::abs(f - k * f_lo), std::abs(f - k * f_hi)) / f;
}

TEST(FrequencyPlacement, SeparationOfClosedFormModesFromTheOrderLines) {
  const TwoMasses t;
  bool u1 = false, u2 = false;
  const double f1 = TwoMasses::Frequency(t.m1, t.kp, t.kd, &u1);  // ≈ 151.8 Hz
  const double f2 = TwoMasses::Frequency(t.m2, t.kp, t.kd, &u2);  // ≈ 101.2 Hz
  ASSERT_TRUE(u1 && u2);
  const PlantAtSpeed plant = [&](double) { return t.Plant(); };
  double worst = 0.0;

  // (a) Running 60 Hz ± 5 %: lines 57–63 Hz and 114–126 Hz; no crossing.
  FrequencyPlacementOptions o;
  o.operating_speed_rad_s = kTwoPi * 60.0;
  o.band_fraction = 0.05;
  o.band_points = 3;
  const FrequencyPlacementResult a = EvaluateFrequencyPlacement(plant, t.Feedback(t.kd), o);
  double expected = HUGE_VAL;
  for (double f : {f1, f2}) {
    for (int k : {1, 2}) expected = std::min(expected, BandSeparation(f, k, 57.0, 63.0));
  }
  worst = std::max(worst, std::abs(a.min_separation - expected));
  EXPECT_FALSE(a.worst.crossing);
  EXPECT_EQ(a.modes_considered, 4);  // two y–z pairs

  // (b) Running at f2/2 ± 5 %: the 2× line crosses the 101 Hz mode inside the band.
  o.operating_speed_rad_s = kTwoPi * f2 / 2 * 1.01;
  const FrequencyPlacementResult b = EvaluateFrequencyPlacement(plant, t.Feedback(t.kd), o);
  EXPECT_EQ(b.min_separation, 0.0);
  EXPECT_TRUE(b.worst.crossing);
  EXPECT_EQ(b.worst.order, 2);
  worst = std::max(worst, std::abs(b.worst.mode_frequency_hz - f2));

  // (c) The same band with orders {1} only and a cap below f1: only the 101 Hz mode, order 1.
  o.orders = {1};
  o.max_frequency_hz = 120.0;
  const FrequencyPlacementResult c = EvaluateFrequencyPlacement(plant, t.Feedback(t.kd), o);
  const double w0 = o.operating_speed_rad_s / kTwoPi;
  worst = std::max(worst, std::abs(c.min_separation - BandSeparation(f2, 1, 0.95 * w0, 1.05 * w0)));
  EXPECT_EQ(c.modes_considered, 2);

  // (d) The second mass overdamped (k_d = 200: ζ > 1): only the first mass's modes count.
  bool u2d = true;
  TwoMasses::Frequency(t.m2, t.kp, 200.0, &u2d);
  ASSERT_FALSE(u2d);
  FrequencyPlacementOptions od;
  od.operating_speed_rad_s = kTwoPi * 60.0;
  od.band_points = 3;
  const FrequencyPlacementResult d = EvaluateFrequencyPlacement(plant, t.Feedback(200.0), od);
  EXPECT_EQ(d.modes_considered, 2);
  double expected_d = HUGE_VAL;
  for (int k : {1, 2}) expected_d = std::min(expected_d, BandSeparation(f1, k, 57.0, 63.0));
  worst = std::max(worst, std::abs(d.min_separation - expected_d));
  std::printf("[ achieved ] separations vs closed form: worst abs. error %.2e (a: %.5f)\n", worst,
              a.min_separation);
  EXPECT_LT(worst, kSeparationTolerance);
}

TEST(FrequencyPlacement, OptionsNameTheBadField) {
  FrequencyPlacementOptions o;
  std::string e;
  o.orders = {1, 0};
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("orders[1]"), std::string::npos) << e;
  o = {};
  o.band_fraction = 1.0;
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("band_fraction"), std::string::npos) << e;
  SynchronousSweepOptions s;
  EXPECT_FALSE(s.IsValid(&e));
  EXPECT_NE(e.find("speeds_rad_s"), std::string::npos) << e;
}

}  // namespace
}  // namespace design::control
