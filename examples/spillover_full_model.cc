// Spillover on the full FE model of Configuration I: every mode of the FE model retained (the
// reduction is then exact), the Table 4.2 sensor offset (sensors 25.4 mm off the actuators) and
// the Table 4.5 gains. A truncated model hides modes above the retained ones, which a
// non-collocated derivative loop can destabilise. Prints, against speed (aligned, no torque: the
// LTI nominal loop), the largest Re lambda and the mode it belongs to, for the full model and for
// 20 modes, with the sensors offset and collocated; then the periodic (Floquet) verdict at the
// points given on the command line (RPM, N m, deg triples) on the full model.
// Usage: example_spillover_full_model [rpm torque deg ...]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "design/control/closed_loop.h"
#include "design/control/closed_loop_modes.h"
#include "design/core/units.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/study/configuration_one.h"

int main(int argc, char** argv) {
  using namespace design;
  for (double offset_mm : {25.4, 0.0}) {
    for (int full = 1; full >= 0; --full) {
      robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
      spec.torsion_damping_ratio = 0.002;  // as config1_pid.toml
      spec.complete_repeated_groups = true;
      for (robust::AmbSite& s : spec.ambs) s.amb.sensor_offset_m = offset_mm * 1e-3;
      if (full) {
        spec.num_modes = 1;
        spec.num_modes = robust::NcvAmbDriveline(spec).fe_model().num_dofs();
      } else {
        spec.num_modes = 20;
      }
      const robust::NcvAmbDriveline d(spec);
      const control::AmbFeedback fb =
          control::UniformFeedback(d.ambs(), study::ConfigurationOneController());
      double worst = -1e300, worst_rpm = 0, worst_hz = 0, worst_zeta = 0;
      for (int i = 0; i <= 50; ++i) {
        const double rpm = 100.0 * i;
        const control::ClosedLoop loop =
            control::AssembleClosedLoop(d.NominalPlant(rpm * units::kRpmToRadPerS), fb);
        for (const control::ClosedLoopMode& m : control::ClosedLoopModes(loop)) {
          if (m.eigenvalue.real() > worst) {
            worst = m.eigenvalue.real();
            worst_rpm = rpm;
            worst_hz = m.frequency_hz;
            worst_zeta = m.damping_ratio;
          }
        }
      }
      std::printf(
          "offset %4.1f mm, %3d modes (%s, %d states, highest %.0f Hz): nominal loop 0-5000 "
          "RPM max Re lambda %+.5f 1/s at %.0f RPM, mode %.1f Hz, zeta %.5f\n",
          offset_mm, d.num_modes(), full ? "full FE model" : "20 modes", 2 * d.num_modes() + 6,
          d.basis_frequencies_rad_s().maxCoeff() / (2 * units::kPi), worst, worst_rpm, worst_hz,
          worst_zeta);
      std::fflush(stdout);
      if (!full || offset_mm == 0.0) continue;
      for (int a = 1; a + 2 < argc; a += 3) {
        robust::DrivelineOperatingPoint p;
        p.speed_rad_s = std::atof(argv[a]) * units::kRpmToRadPerS;
        p.load_torque_N_m = std::atof(argv[a + 1]);
        p.misalignment_v_rad = std::atof(argv[a + 2]) * units::kDegToRad;
        floquet::FloquetOptions o;
        o.multiplier_tolerance = 1e-6;
        o.associate_nominal_modes = true;
        robust::StabilityWorkspace ws;
        const floquet::PreparedSystem sys(
            robust::ClosedLoopSystem(d.Plant(p, d.Kinematics(p)), fb));
        floquet::FloquetWorkspace fws(sys);
        const floquet::FloquetResult r = floquet::AnalyzeFloquet(sys, o, &fws);
        const floquet::FloquetMultiplier& top = r.multipliers.front();
        std::printf(
            "  Floquet at %s RPM, %s N m, %s deg: %s; %s; dominant multiplier's mode %.1f Hz\n",
            argv[a], argv[a + 1], argv[a + 2], r.BriefReport().c_str(), r.message.c_str(),
            top.frequency_rad_s / (2 * units::kPi));
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
