// Configuration I: what forms and what moves the ~4090 RPM, 8 deg zone that keeps the Table 4.5
// design from being robust (20 modes, zeta_phi = 0.002 as config1_pid.toml). Prints the nominal
// closed-loop modes at 4088 RPM beside 2 Omega and 4 Omega, the dominant Floquet multipliers at
// 4088 RPM, 2500 N m, 8 deg with their nominal modes, and the worst exponent over 3900-4300 RPM
// (step 5 RPM, 2500 N m, 8 deg) for the baseline and for changed joint phasing and AMB rotor
// masses, and over a uniform 50-point 0-5000 RPM axis as the thesis could afford.
// Usage: example_config1_zone_probe
#include <cmath>
#include <cstdio>
#include <vector>

#include "design/control/closed_loop.h"
#include "design/control/closed_loop_modes.h"
#include "design/core/units.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"

namespace {

using namespace design;

// max Re lambda over `rpms` at 2500 N m, 8 deg, and the speed where it is reached.
double WorstOverSpeeds(const robust::NcvAmbDriveline& d, const std::vector<double>& rpms,
                       double* at_rpm) {
  const control::AmbFeedback fb =
      control::UniformFeedback(d.ambs(), study::ConfigurationOneController());
  robust::DrivelineOperatingPoint p;
  p.load_torque_N_m = 2500;
  p.misalignment_v_rad = 8 * units::kDegToRad;
  const robust::NcvDrivelineKinematics kin = d.Kinematics(p);
  robust::StabilityWorkspace ws;
  floquet::FloquetOptions o;
  o.multiplier_tolerance = 1e-6;
  o.associate_nominal_modes = false;
  double worst = -1e300;
  for (double rpm : rpms) {
    p.speed_rad_s = rpm * units::kRpmToRadPerS;
    const robust::PointStability s = robust::EvaluatePointStability(d.Plant(p, kin), fb, o, &ws);
    if (s.max_real_exponent_per_s > worst) {
      worst = s.max_real_exponent_per_s;
      *at_rpm = rpm;
    }
  }
  return worst;
}

void Report(const char* what, const robust::NcvAmbDrivelineSpec& spec,
            const std::vector<double>& rpms) {
  const robust::NcvAmbDriveline d(spec);
  double at = 0;
  const double worst = WorstOverSpeeds(d, rpms, &at);
  std::printf("%-40s worst max Re lambda %+.4f 1/s at %.0f RPM\n", what, worst, at);
  std::fflush(stdout);
}

}  // namespace

int main() {
  robust::NcvAmbDrivelineSpec base = study::ConfigurationOneSpec();
  base.torsion_damping_ratio = 0.002;
  std::vector<double> fine, uniform;
  for (double r = 3900; r <= 4300; r += 5) fine.push_back(r);
  for (int i = 0; i < 50; ++i) uniform.push_back(5000.0 * i / 49);
  {
    const robust::NcvAmbDriveline d(base);
    const control::AmbFeedback fb =
        control::UniformFeedback(d.ambs(), study::ConfigurationOneController());
    const double omega = 4088 * units::kRpmToRadPerS;
    std::printf("4088 RPM: 2 Omega = %.2f Hz, 4 Omega = %.2f Hz\n", omega / units::kPi,
                2 * omega / units::kPi);
    const control::ClosedLoop loop = control::AssembleClosedLoop(d.NominalPlant(omega), fb);
    for (const control::ClosedLoopMode& m : control::ClosedLoopModes(loop))
      if (m.frequency_hz > 0 && m.damping_ratio < 0.2)
        std::printf("  nominal mode %7.2f Hz, zeta %.5f\n", m.frequency_hz, m.damping_ratio);
    robust::DrivelineOperatingPoint p;
    p.speed_rad_s = omega;
    p.load_torque_N_m = 2500;
    p.misalignment_v_rad = 8 * units::kDegToRad;
    const floquet::PreparedSystem sys(robust::ClosedLoopSystem(d.Plant(p, d.Kinematics(p)), fb));
    floquet::FloquetWorkspace ws(sys);
    const floquet::FloquetResult r = floquet::AnalyzeFloquet(sys, {}, &ws);
    for (std::size_t i = 0; i < 4 && i < r.multipliers.size(); ++i) {
      const floquet::FloquetMultiplier& m = r.multipliers[i];
      const std::complex<double> nominal =
          m.nominal_mode >= 0 ? r.nominal_eigenvalues[m.nominal_mode] : 0.0;
      std::printf(
          "  mu %+.6f%+.6fi (|mu| %.6f), Re lambda %+.4f 1/s, %.2f Hz; nominal mode %.2f Hz "
          "(Re %.3f 1/s), participation %.2f\n",
          m.multiplier.real(), m.multiplier.imag(), std::abs(m.multiplier), m.exponent_per_s.real(),
          m.frequency_rad_s / (2 * units::kPi), std::abs(nominal.imag()) / (2 * units::kPi),
          nominal.real(), m.participation);
    }
  }
  Report("baseline, 3900-4300 RPM", base, fine);
  Report("baseline, uniform 50-point 0-5000 RPM", base, uniform);
  for (double deg : {45.0, 90.0}) {
    robust::NcvAmbDrivelineSpec s = base;
    s.joints[1].phase_rad += deg * units::kDegToRad;
    Report(deg == 45.0 ? "joint B phase +45 deg" : "joint B phase +90 deg", s, fine);
  }
  for (double scale : {0.0, 2.0}) {
    robust::NcvAmbDrivelineSpec s = base;
    for (robust::AmbSite& a : s.ambs) {
      a.amb.rotor_mass_kg *= scale;
      a.amb.rotor_polar_inertia_kg_m2 *= scale;
      a.amb.rotor_transverse_inertia_kg_m2 *= scale;
    }
    Report(scale == 0.0 ? "AMB rotors massless" : "AMB rotor mass and inertias x2", s, fine);
  }
  return 0;
}
