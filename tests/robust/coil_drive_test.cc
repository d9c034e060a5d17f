// The coil drive of a steady control current (robust/coil_drive.h), each number against
// something independent of CoilDrive's harmonic sums:
//  - the derived coil inductance against the force law: ½ i² |dL/dh| by central differences
//    of CoilInductance over the gap equals one electromagnet's force of control::AmbForce;
//  - one harmonic in closed form: peak slew rate kΩ|I_k|, peak coil voltage
//    R i_bias + |R + ikΩL| |I_k|, and (R = 0) the peak coil power L kΩ a max|sin θ (i_b +
//    a cos θ)|, whose maximiser solves 2a c² + i_b c − a = 0 for c = cos θ;
//  - the time-domain simulation (robust/avc_simulation.h) of Configuration I at the thesis's
//    point (4815 RPM, 488 N·m, 6°) with the MHAVC input held at its converged value: the
//    finite-difference slew rate and coil voltage of the simulated current waveform against
//    CoilDrive of the converged harmonics.

#include "design/robust/coil_drive.h"

#include <gtest/gtest.h>

#include <cmath>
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
    const CoilDriveLevels d = CoilDrive(i, na, nh, omega, ambs);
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
  EXPECT_THROW(CoilDrive(Eigen::VectorXd::Zero(3), na, nh, omega, ambs), InputError);
  EXPECT_THROW(CoilDrive(Eigen::VectorXd::Zero(na * (2 * nh + 1)), na, nh, 0.0, ambs), InputError);
}

const NcvAmbDriveline& Driveline() { return test_support::NineModeConfigurationOne(); }

// The MHAVC input held at the converged U_c from the first update on, the loop simulated to
// its periodic state, and the current waveform's largest |di/dt| and coil voltage
// R (i_b ± i) ± L di/dt (central differences of the kept samples) against CoilDrive of the
// converged harmonics I_c that the quasi-steady prediction of the same sampled loop gives.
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
  const CoilDriveLevels predicted = CoilDrive(p.predicted->I_c, na, nh, omega, p.actual.axis_ambs);
  const CoilDriveLevels continuous =
      CoilDrive(p.predicted_continuous->I_c, na, nh, omega, p.actual.axis_ambs);
  // The last 20 revolutions (0.25 s), long after the input was applied.
  const std::vector<Eigen::VectorXd>& i = s.history.current_A;
  const std::size_t n = i.size(), from = n - static_cast<std::size_t>(0.25 * fs);
  Eigen::VectorXd slew = Eigen::VectorXd::Zero(na), voltage = Eigen::VectorXd::Zero(na);
  for (std::size_t j = from; j + 1 < n; ++j) {
    const Eigen::VectorXd rate = (i[j + 1] - i[j - 1]) * (fs / 2);
    for (int a = 0; a < na; ++a) {
      const control::AmbOptions& amb = p.actual.axis_ambs[static_cast<std::size_t>(a)];
      const double L = control::CoilInductance(amb), R = amb.coil.resistance_ohm;
      const double ib = amb.bias_current_A;
      slew(a) = std::max(slew(a), std::abs(rate(a)));
      const double plus = R * (ib + i[j](a)) + L * rate(a);
      const double minus = R * (ib - i[j](a)) - L * rate(a);
      voltage(a) = std::max({voltage(a), std::abs(plus), std::abs(minus)});
    }
  }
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
            << "; peak coil power " << predicted.overall_peak_power_W << " W\n";
  EXPECT_LT(slew_err, 0.02);
  EXPECT_LT(voltage_err, 0.02);
}

}  // namespace
}  // namespace design::robust
