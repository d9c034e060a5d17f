// The coil drive of a steady control current (robust/coil_drive.h), each number against
// something independent of CoilDrive's harmonic sums:
//  - the derived coil inductance against the force law: ½ i² |dL/dh| by central differences
//    of CoilInductance over the gap equals one electromagnet's force of control::AmbForce;
//  - one harmonic in closed form: peak slew rate kΩ|I_k|, peak coil voltage
//    R i_bias + |R + ikΩL| |I_k|, and (R = 0) the peak coil power L kΩ a max|sin θ (i_b +
//    a cos θ)|, whose maximiser solves 2a c² + i_b c − a = 0 for c = cos θ; with the rotor
//    moving at the coil plane, R i_bias + |R I_k + ikΩ (L I_k + c X_k)| with phasors I_k, X_k;
//  - the motional coefficient c against the flux linkage (central differences of
//    L(h − x) i_bias over x) and the energy identity: the power the motional emfs of both coils
//    absorb equals k_i i ẋ, k_i by central differences of control::AmbForce and ẋ of the
//    test's own waveform;
//  - the time-domain simulation (robust/avc_simulation.h) of Configuration I at the thesis's
//    point (4815 RPM, 488 N·m, 6°) with the MHAVC input held at its converged value: the
//    finite-difference slew rate and coil voltage (motional term from the simulated coil-plane
//    displacement) of the simulated waveforms against CoilDrive of the converged harmonics.

#include "design/robust/coil_drive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>

#include "design/control/amb.h"
#include "design/core/error.h"
#include "design/core/units.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_simulation.h"
#include "design/robust/avc_simulation_case.h"
#include "design/study/configuration_one.h"
#include "nine_mode_driveline.h"

namespace design::robust {
namespace {

constexpr double kClosedForm = 1e-9;  // relative: sampling + golden-section refinement

TEST(CoilDrive, DerivedInductanceIsTheOneTheForceLawImplies) {
  const control::AmbOptions amb;  // Table 4.2: G_b = 9.1e-6 N m^2/A^2, gap 500 um
  const double L = control::CoilInductance(amb);
  std::cout << "[ achieved ] L = 2 G_b / h_gap = " << L * 1e3 << " mH\n";
  EXPECT_NEAR(L, 2 * 9.1e-6 / 500e-6, 1e-15);
  // One coil's force from the nonlinear law: i = i_bias puts 2 i_bias in coil "+" and none in
  // coil "-", so F = G_b (2 i_bias)^2 / h^2 is that coil's alone.
  const double i = 2 * amb.bias_current_A;
  const double force = control::AmbForce(amb, 0.0, amb.bias_current_A);
  const double dh = 1e-9;
  control::AmbOptions wider = amb, narrower = amb;
  wider.gap_m += dh;
  narrower.gap_m -= dh;
  wider.backup_gap_m = narrower.backup_gap_m = 100e-6;
  const double dL_dh =
      (control::CoilInductance(wider) - control::CoilInductance(narrower)) / (2 * dh);
  const double co_energy_force = 0.5 * i * i * std::abs(dL_dh);
  std::cout << "[ achieved ] F(AmbForce) = " << force << " N, 1/2 i^2 |dL/dh| = " << co_energy_force
            << " N (relative difference " << std::abs(co_energy_force / force - 1) << ")\n";
  EXPECT_NEAR(co_energy_force / force, 1.0, 1e-6);

  control::AmbOptions given = amb;
  given.coil.inductance_H = 12e-3;
  EXPECT_EQ(control::CoilInductance(given), 12e-3);
  given.coil.supply_voltage_V = 0;
  std::string why;
  EXPECT_FALSE(given.IsValid(&why));
  EXPECT_NE(why.find("supply_voltage_V"), std::string::npos) << why;
}

TEST(CoilDrive, OneHarmonicInClosedForm) {
  const int na = 2, nh = 4;
  const double omega = 4815 * units::kRpmToRadPerS;
  std::vector<control::AmbOptions> ambs(na);
  ambs[0].coil.resistance_ohm = 1.5;
  ambs[1].coil.resistance_ohm = 0.0;  // for the power's closed form
  ambs[1].coil.inductance_H = 20e-3;
  for (int k = 1; k <= nh; ++k) {
    Eigen::VectorXd i = Eigen::VectorXd::Zero(na * (2 * nh + 1));
    const double s0 = 0.3, c0 = -0.4, s1 = 0.05, c1 = 0.7;  // |I| = 0.5 and 0.7018
    i((2 * k - 1) * na + 0) = s0;
    i(2 * k * na + 0) = c0;
    i((2 * k - 1) * na + 1) = s1;
    i(2 * k * na + 1) = c1;
    const CoilDriveLevels d = CoilDrive(i, Eigen::VectorXd::Zero(i.size()), na, nh, omega, ambs);
    const double w = k * omega;
    for (int a = 0; a < na; ++a) {
      const double amp = a == 0 ? std::hypot(s0, c0) : std::hypot(s1, c1);
      const double L = control::CoilInductance(ambs[a]), R = ambs[a].coil.resistance_ohm;
      const double bias = ambs[a].bias_current_A;
      EXPECT_NEAR(d.peak_slew_rate_A_s(a) / (w * amp), 1.0, kClosedForm) << k << " " << a;
      EXPECT_NEAR(d.peak_voltage_V(a) / (R * bias + std::hypot(R, w * L) * amp), 1.0, kClosedForm)
          << k << " " << a;
    }
    // R = 0: |p| = L w a |sin θ (i_b + a cos θ)| with the phase of i shifted to a cos θ.
    const double a = std::hypot(s1, c1), ib = ambs[1].bias_current_A;
    const double c = (-ib + std::sqrt(ib * ib + 8 * a * a)) / (4 * a);
    const double power =
        control::CoilInductance(ambs[1]) * w * a * std::sqrt(1 - c * c) * (ib + a * c);
    EXPECT_NEAR(d.peak_power_W(1) / power, 1.0, kClosedForm) << k;
    // The limit ratio is the largest of the three over the default limits.
    const control::AmbCoilOptions lim;
    EXPECT_DOUBLE_EQ(d.limit_ratio(1), std::max({d.peak_voltage_V(1) / lim.supply_voltage_V,
                                                 d.peak_slew_rate_A_s(1) / lim.slew_rate_limit_A_s,
                                                 d.peak_power_W(1) / lim.control_power_limit_W}));
    EXPECT_EQ(d.overall_peak_slew_rate_A_s, d.peak_slew_rate_A_s.maxCoeff());
  }
  std::cout << "[ achieved ] one harmonic: slew, voltage and power equal their closed forms to "
            << kClosedForm << " (relative)\n";
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(na * (2 * nh + 1));
  EXPECT_THROW(CoilDrive(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), na, nh, omega, ambs),
               InputError);
  EXPECT_THROW(CoilDrive(zero, zero, na, nh, 0.0, ambs), InputError);
  EXPECT_THROW(CoilDrive(zero, Eigen::VectorXd::Zero(3), na, nh, omega, ambs), InputError);
}

// The motional coefficient c = 2 G_b i_bias / h_gap^2 of the Table 4.2 AMB, written out from
// the AMB data (not through control::LinearizeAmb).
double MotionalCoefficient(const control::AmbOptions& amb) {
  return 2 * amb.force_constant_N_m2_A2 * amb.bias_current_A / (amb.gap_m * amb.gap_m);
}

TEST(CoilDrive, OneHarmonicWithTheRotorMovingInClosedForm) {
  const int na = 2, nh = 3;
  const double omega = 4815 * units::kRpmToRadPerS;
  std::vector<control::AmbOptions> ambs(na);
  ambs[0].coil.resistance_ohm = 1.5;
  ambs[1].coil.inductance_H = 20e-3;  // a given L: c stays the force law's
  ambs[1].bias_current_A = 2.0;
  ambs[1].gap_m = 400e-6;
  for (int k = 1; k <= nh; ++k) {
    Eigen::VectorXd i = Eigen::VectorXd::Zero(na * (2 * nh + 1)), x = i;
    // i = i_s sin + i_c cos: phasor I = i_c − i i_s (Re(I e^{ikφ})); likewise X.
    const double is[2] = {0.3, 0.05}, ic[2] = {-0.4, 0.7};
    const double xs[2] = {20e-6, -35e-6}, xc[2] = {-15e-6, 10e-6};
    for (int a = 0; a < na; ++a) {
      i((2 * k - 1) * na + a) = is[a];
      i(2 * k * na + a) = ic[a];
      x((2 * k - 1) * na + a) = xs[a];
      x(2 * k * na + a) = xc[a];
    }
    i(0) = 0.2;  // a mean current moves the coil voltage by R i_0, no rate
    const CoilDriveLevels d = CoilDrive(i, x, na, nh, omega, ambs);
    const CoilDriveLevels still =
        CoilDrive(i, Eigen::VectorXd::Zero(x.size()), na, nh, omega, ambs);
    const double w = k * omega;
    for (int a = 0; a < na; ++a) {
      const std::complex<double> I(ic[a], -is[a]), X(xc[a], -xs[a]), jw(0.0, w);
      const double L = control::CoilInductance(ambs[a]), R = ambs[a].coil.resistance_ohm;
      const double c = MotionalCoefficient(ambs[a]), bias = ambs[a].bias_current_A;
      const double mean = a == 0 ? i(0) : 0.0;
      // v+ − R i_b = R i_0 + Re(V e^{ikφ}), whose largest magnitude is |R i_0| + |V|.
      const double v = R * bias + std::abs(R * mean) + std::abs(R * I + jw * (L * I + c * X));
      EXPECT_NEAR(d.peak_voltage_V(a) / v, 1.0, kClosedForm) << k << " " << a;
      EXPECT_EQ(d.peak_slew_rate_A_s(a), still.peak_slew_rate_A_s(a)) << k << " " << a;
      EXPECT_NEAR(d.peak_motional_voltage_V(a) / (c * w * std::abs(X)), 1.0, kClosedForm)
          << k << " " << a;
      EXPECT_EQ(still.peak_motional_voltage_V(a), 0.0);
      EXPECT_GT(std::abs(d.peak_voltage_V(a) - still.peak_voltage_V(a)), 1e-3 * v) << k << " " << a;
    }
  }
  std::cout << "[ achieved ] one harmonic with coil-plane motion: voltage equals "
               "R i_b + |R i_0| + |R I + ikW (L I + c X)| to "
            << kClosedForm << " (relative); c = " << MotionalCoefficient(ambs[0]) << " V s/m\n";
}

// Coil "+" carries i_bias + i over the gap h − x, its flux linkage λ = L(h − x) (i_bias + i):
// ∂λ/∂x at the centre, by central differences of CoilInductance over the gap, is the motional
// coefficient c. The power the two coils' motional emfs absorb, Σ ±c ẋ (i_bias ± i), equals the
// mechanical power k_i i ẋ of the current's force on the rotor, k_i = ∂F/∂i by central
// differences of the nonlinear law (control::AmbForce) and ẋ by central differences of the
// test's own waveform x(t).
TEST(CoilDrive, MotionalEmfsAbsorbTheControlForcesMechanicalPower) {
  const int na = 1, nh = 3;
  const double omega = 3000 * units::kRpmToRadPerS;
  control::AmbOptions amb;
  amb.coil.resistance_ohm = 0.7;
  const double h = amb.gap_m, dh = 1e-9, ib = amb.bias_current_A;
  control::AmbOptions closer = amb, farther = amb;
  closer.gap_m -= dh;
  farther.gap_m += dh;
  closer.backup_gap_m = farther.backup_gap_m = 100e-6;
  // x up by dh: the gap h − x shrinks.
  const double dlambda_dx =
      (control::CoilInductance(closer) - control::CoilInductance(farther)) * ib / (2 * dh);
  const double c = CoilMotionalCoefficient(amb);
  std::cout << "[ achieved ] c = " << c << " V s/m, d(lambda+)/dx = " << dlambda_dx
            << " (relative difference " << std::abs(c / dlambda_dx - 1) << ")\n";
  EXPECT_NEAR(c / dlambda_dx, 1.0, 1e-6);
  EXPECT_NEAR(c, 0.5 * 4 * amb.force_constant_N_m2_A2 * ib / (h * h), 1e-12 * c);

  const double di = 1e-6;
  const double k_i =
      (control::AmbForce(amb, 0.0, di) - control::AmbForce(amb, 0.0, -di)) / (2 * di);
  Eigen::VectorXd i(2 * nh + 1), x(2 * nh + 1);
  i << 0.1, 0.5, -0.3, 0.2, 0.25, -0.1, 0.05;
  x << 2e-6, -30e-6, 12e-6, 8e-6, -5e-6, 3e-6, 4e-6;
  auto waveform = [&](const Eigen::VectorXd& s, double phase) {
    double v = s(0);
    for (int k = 1; k <= nh; ++k)
      v += s(2 * k - 1) * std::sin(k * phase) + s(2 * k) * std::cos(k * phase);
    return v;
  };
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(x.size());
  double worst = 0.0, scale = 0.0;
  for (int n = 0; n < 37; ++n) {
    const double phase = 0.17 + n * 2 * units::kPi / 37, dt = 1e-7;
    const CoilInstant moving = CoilStateAt(i, x, na, nh, omega, amb, 0, phase);
    const CoilInstant fixed = CoilStateAt(i, still, na, nh, omega, amb, 0, phase);
    const double electrical =
        (moving.voltage_plus_V - fixed.voltage_plus_V) * moving.current_plus_A +
        (moving.voltage_minus_V - fixed.voltage_minus_V) * moving.current_minus_A;
    const double x_rate =
        (waveform(x, phase + omega * dt) - waveform(x, phase - omega * dt)) / (2 * dt);
    const double mechanical = k_i * waveform(i, phase) * x_rate;
    worst = std::max(worst, std::abs(electrical - mechanical));
    scale = std::max(scale, std::abs(mechanical));
    EXPECT_NEAR(moving.current_plus_A - moving.current_minus_A, 2 * waveform(i, phase), 1e-12);
  }
  std::cout << "[ achieved ] motional power vs k_i i dx/dt over 37 phases: worst difference "
            << worst / scale << " of the largest " << scale << " W\n";
  EXPECT_LT(worst, 1e-6 * scale);
  EXPECT_THROW(CoilStateAt(i, x, na, nh, omega, amb, 1, 0.0), InputError);
}

const NcvAmbDriveline& Driveline() { return test_support::NineModeConfigurationOne(); }

// The MHAVC input held at the converged U_c from the first update on, the loop simulated to
// its periodic state, and the current waveform's largest |di/dt| and coil voltage
// R (i_b ± i) ± (L di/dt + c dx/dt) (central differences of the kept samples; x the simulated
// coil-plane orbit along the control axes) against CoilDrive of the converged harmonics I_c,
// X_c that the quasi-steady prediction of the same sampled loop gives.
TEST(CoilDrive, EqualsTheTimeDomainSimulationAtTheConvergedState) {
  const control::AmbFeedback feedback =
      control::UniformFeedback(Driveline().ambs(), study::ConfigurationOneController());
  AvcSimulationCase c;
  c.point.speed_rad_s = 4815 * units::kRpmToRadPerS;
  c.point.load_torque_N_m = 488;
  c.point.misalignment_v_rad = 6 * units::kDegToRad;
  c.num_harmonics = 4;
  c.start_on_orbit = true;
  c.harmonic.relative_tolerance = 1e-10;
  c.harmonic.max_balance_harmonics = 40;
  c.simulation.duration_s = 1.2;
  c.simulation.sample_rate_Hz = 40000;
  c.simulation.avc = true;
  c.simulation.avc_start_s = 0.05;
  c.simulation.update_period_s = 10.0;  // one update, at avc_start_s
  c.simulation.weights = {1.0, 1e-11};
  c.simulation.saturation = false;
  c.simulation.contact.enabled = false;
  c.simulation.record_every_samples = 1;
  const PreparedAvcSimulation first = PrepareAvcSimulation(Driveline(), feedback, c);
  ASSERT_TRUE(first.predicted.has_value());
  ASSERT_TRUE(first.predicted->converges);
  c.simulation.prescribed_inputs = {first.predicted->U_c};
  const PreparedAvcSimulation p = PrepareAvcSimulation(Driveline(), feedback, c);
  AvcSimulationState s = p.simulation->InitialState();
  s.x = p.initial_state;
  AdvanceAvcSimulation(*p.simulation, &s);
  ASSERT_EQ(s.updates.size(), 1u);

  const int na = p.actual.num_axes, nh = p.actual.num_harmonics;
  const double omega = c.point.speed_rad_s, fs = c.simulation.sample_rate_Hz;
  const CoilDriveLevels predicted =
      CoilDrive(p.predicted->I_c, p.predicted->X_c, na, nh, omega, p.actual.axis_ambs);
  const CoilDriveLevels continuous = CoilDrive(
      p.predicted_continuous->I_c, p.predicted_continuous->X_c, na, nh, omega, p.actual.axis_ambs);
  const CoilDriveLevels still =
      CoilDrive(p.predicted->I_c, Eigen::VectorXd::Zero(p.predicted->X_c.size()), na, nh, omega,
                p.actual.axis_ambs);
  // The last 20 revolutions (0.25 s), long after the input was applied.
  const std::vector<Eigen::VectorXd>& i = s.history.current_A;
  // The coil-plane displacement along the control axes: each AMB's (v, w) orbit rotated.
  std::vector<Eigen::VectorXd> x;
  for (const Eigen::VectorXd& orbit : s.history.orbit_m) {
    Eigen::VectorXd xb(na);
    for (int k = 0; 2 * k < na; ++k) {
      xb.segment<2>(2 * k) =
          control::ControlAxisRotation(
              p.actual.axis_ambs[static_cast<std::size_t>(2 * k)].control_axis_angle_rad) *
          orbit.segment<2>(2 * k);
    }
    x.push_back(xb);
  }
  const std::size_t n = i.size(), from = n - static_cast<std::size_t>(0.25 * fs);
  ASSERT_EQ(x.size(), n);
  Eigen::VectorXd slew = Eigen::VectorXd::Zero(na), voltage = Eigen::VectorXd::Zero(na);
  Eigen::VectorXd motional = Eigen::VectorXd::Zero(na);
  for (std::size_t j = from; j + 1 < n; ++j) {
    const Eigen::VectorXd rate = (i[j + 1] - i[j - 1]) * (fs / 2);
    const Eigen::VectorXd velocity = (x[j + 1] - x[j - 1]) * (fs / 2);
    for (int a = 0; a < na; ++a) {
      const control::AmbOptions& amb = p.actual.axis_ambs[static_cast<std::size_t>(a)];
      const double L = control::CoilInductance(amb), R = amb.coil.resistance_ohm;
      const double ib = amb.bias_current_A, cm = MotionalCoefficient(amb);
      slew(a) = std::max(slew(a), std::abs(rate(a)));
      const double emf = L * rate(a) + cm * velocity(a);
      const double plus = R * (ib + i[j](a)) + emf;
      const double minus = R * (ib - i[j](a)) - emf;
      voltage(a) = std::max({voltage(a), std::abs(plus), std::abs(minus)});
      motional(a) = std::max(motional(a), std::abs(cm * velocity(a)));
    }
  }
  // The motional voltage alone, c max |dx/dt|, against the predicted coil-plane harmonics X_c
  // summed here at 3600 phases (and, for contrast, the sensor-plane Y_c, which the coils do
  // not follow).
  auto peak_motional = [&](const Eigen::VectorXd& stacked) {
    Eigen::VectorXd peak = Eigen::VectorXd::Zero(na);
    for (int n_phase = 0; n_phase < 3600; ++n_phase) {
      const double phase = n_phase * 2 * units::kPi / 3600;
      for (int a = 0; a < na; ++a) {
        double rate = 0.0;
        for (int k = 1; k <= nh; ++k) {
          rate += k * omega *
                  (stacked((2 * k - 1) * na + a) * std::cos(k * phase) -
                   stacked(2 * k * na + a) * std::sin(k * phase));
        }
        const double cm = MotionalCoefficient(p.actual.axis_ambs[static_cast<std::size_t>(a)]);
        peak(a) = std::max(peak(a), std::abs(cm * rate));
      }
    }
    return peak;
  };
  const Eigen::VectorXd motional_coil = peak_motional(p.predicted->X_c);
  const Eigen::VectorXd motional_sensor = peak_motional(p.predicted->Y_c);
  const double motional_err =
      (motional - motional_coil).cwiseAbs().maxCoeff() / motional_coil.maxCoeff();
  const double sensor_err =
      (motional - motional_sensor).cwiseAbs().maxCoeff() / motional_coil.maxCoeff();
  const double slew_err = ((slew - predicted.peak_slew_rate_A_s).cwiseAbs().maxCoeff()) /
                          predicted.overall_peak_slew_rate_A_s;
  const double voltage_err = ((voltage - predicted.peak_voltage_V).cwiseAbs().maxCoeff()) /
                             predicted.overall_peak_voltage_V;
  std::cout << "[ achieved ] 4815 RPM, 488 N m, 6 deg, f_s = " << fs << " Hz: peak slew rate "
            << slew.maxCoeff() << " A/s (simulated) vs " << predicted.overall_peak_slew_rate_A_s
            << " A/s (CoilDrive of I_c; continuous MHAVC " << continuous.overall_peak_slew_rate_A_s
            << "), worst axis error " << slew_err << "; peak coil voltage " << voltage.maxCoeff()
            << " V vs " << predicted.overall_peak_voltage_V << " V (continuous "
            << continuous.overall_peak_voltage_V << "), worst axis error " << voltage_err
            << "; peak coil power " << predicted.overall_peak_power_W
            << " W; peak motional voltage " << motional.maxCoeff() << " V (simulated) vs "
            << motional_coil.maxCoeff() << " V (X_c), worst axis error " << motional_err
            << " (the sensor plane's Y_c: " << sensor_err << "); peak coil voltage without it "
            << still.overall_peak_voltage_V << " V\n";
  EXPECT_LT(slew_err, 0.02);
  EXPECT_LT(voltage_err, 0.02);
  EXPECT_LT(motional_err, 0.02);
  // CoilDrive's own motional peak (sampled and refined) against the 3600-phase sum above.
  EXPECT_NEAR(predicted.overall_peak_motional_voltage_V / motional_coil.maxCoeff(), 1.0, 1e-4);
}

}  // namespace
}  // namespace design::robust
