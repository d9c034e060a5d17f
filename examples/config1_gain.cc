// Configuration I through the C++ API (thesis Ch. 4): build the AMB–NCV driveline, change a PID
// gain, and evaluate the robust stability index S and the worst Floquet exponent over a small
// operating box. Usage: example_config1_gain [kd_A_s_m]
#include <cstdio>
#include <cstdlib>

#include "design/core/units.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"

int main(int argc, char** argv) {
  using namespace design;
  // The library's Configuration I (Tables 4.1–4.3); any field of the spec can be changed here.
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 12;  // a lighter model for the example
  const robust::NcvAmbDriveline driveline(spec);

  control::AxisControllerOptions controller;  // Table 4.5: kp 15000, kd 175, kI 1000
  controller.pid.kd_A_s_m = argc > 1 ? std::atof(argv[1]) : 100.0;  // the changed gain

  // A small box: 0–5000 RPM, 0 and 2500 N·m, 0 and 4°; speeds refined at combination speeds.
  robust::OperatingBox box = robust::DefaultBox(4, 2, 2);
  box.misalignments_rad = {0.0, 4.0 * units::kDegToRad};
  const control::AmbFeedback feedback = control::UniformFeedback(driveline.ambs(), controller);
  box.speeds_rad_s = robust::RefineSpeedsAtCombinations(driveline, feedback, box.speeds_rad_s);
  const robust::OperatingBoxKinematics kinematics = robust::ComputeBoxKinematics(driveline, box);

  floquet::FloquetOptions floquet;
  floquet.multiplier_tolerance = 1e-6;
  const robust::RobustStabilityResult r = robust::EvaluateRobustStabilityParallel(
      driveline, kinematics, feedback, floquet, parallel::Parallelism{2});
  const robust::DrivelineOperatingPoint worst = box.Point(r.worst_point);
  std::printf("kp = %.0f A/m, kd = %.1f A s/m, kI = %.0f A/(m s)\n", controller.pid.kp_A_m,
              controller.pid.kd_A_s_m, controller.pid.ki_A_m_s);
  std::printf(
      "%zu operating points: S = %.3f, worst max Re(lambda) = %.4e 1/s at %.0f RPM, "
      "%.0f N m, %.1f deg\n",
      box.size(), r.index, r.worst_exponent_per_s, worst.speed_rad_s / units::kRpmToRadPerS,
      worst.load_torque_N_m, worst.misalignment_v_rad / units::kDegToRad);
  return r.robustly_stable ? 0 : 1;
}
