// Configuration I: how the robust verdict depends on the model order. For the thesis's design
// (Table 4.5) and the PID optimum of studies/optimize/config1_pid.toml (k_p 12706, k_d 6.37),
// each over its own coarse box (config1_pid.toml: 6 base speeds refined at the design's
// combination speeds, 0 and 2500 N m, 0 and 8 deg), for N retained modes of the plain basis and
// of the statically corrected one (one static mode per AMB axis added): S, the unstable points,
// the worst Floquet exponent and where, and the levitation limit. Writes a CSV (one row per
// design, basis and order) for scripts/plot_verdict_vs_model_order.py.
// Usage: example_verdict_vs_model_order out.csv [threads] [plain|corrected|both] [N ...]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "design/control/levitation.h"
#include "design/core/units.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"

int main(int argc, char** argv) {
  using namespace design;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s out.csv [threads] [plain|corrected|both] [modes ...]\n",
                 argv[0]);
    return 2;
  }
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  const std::string bases = argc > 3 ? argv[3] : "both";
  const int first_basis = bases == "corrected" ? 1 : 0, last_basis = bases == "plain" ? 0 : 1;
  std::vector<int> orders;
  for (int i = 4; i < argc; ++i) orders.push_back(std::atoi(argv[i]));
  if (orders.empty()) orders = {9, 12, 20, 24, 30, 40};
  struct Design {
    const char* name;
    double kp_A_m, kd_A_s_m;
  };
  const Design designs[] = {{"table_4_5", 15000.0, 175.0}, {"optimum", 12706.0, 6.37}};
  std::FILE* out = std::fopen(argv[1], "w");
  if (out == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 2;
  }
  std::fprintf(out,
               "design,static_correction,modes,states,highest_retained_Hz,levitation_limit_A_m,"
               "S,points,unstable_points,worst_exponent_per_s,worst_rpm,worst_torque_N_m,"
               "worst_deg\n");
  for (int corrected = first_basis; corrected <= last_basis; ++corrected) {
    for (int modes : orders) {
      robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
      spec.num_modes = modes;
      spec.static_correction = corrected != 0;
      spec.torsion_damping_ratio = 0.002;  // as config1_pid.toml
      spec.complete_repeated_groups = true;
      const robust::NcvAmbDriveline driveline(spec);
      const double limit =
          control::FindLevitationLimit(driveline.NominalPlant(0.0).stiffness, driveline.ambs())
              .kp_A_m;
      const int states = 2 * driveline.num_modes() + 6;
      for (const Design& d : designs) {
        control::AxisControllerOptions k = study::ConfigurationOneController();
        k.pid.kp_A_m = d.kp_A_m;
        k.pid.kd_A_s_m = d.kd_A_s_m;
        const control::AmbFeedback fb = control::UniformFeedback(driveline.ambs(), k);
        robust::OperatingBox box = robust::DefaultBox(6, 2, 2);
        box.speeds_rad_s = robust::RefineSpeedsAtCombinations(driveline, fb, box.speeds_rad_s);
        const robust::OperatingBoxKinematics kin = robust::ComputeBoxKinematics(driveline, box);
        floquet::FloquetOptions o;
        o.multiplier_tolerance = 1e-6;  // as config1_pid.toml
        const robust::RobustStabilityResult r = robust::EvaluateRobustStabilityParallel(
            driveline, kin, fb, o, parallel::Parallelism{threads});
        const robust::DrivelineOperatingPoint w = box.Point(r.worst_point);
        std::fprintf(out, "%s,%d,%d,%d,%.1f,%.1f,%.6f,%zu,%zu,%.6f,%.0f,%.0f,%.1f\n", d.name,
                     corrected, driveline.num_modes(), states,
                     driveline.basis_frequencies_rad_s().maxCoeff() / (2 * units::kPi), limit,
                     r.index, box.size(), r.unstable_count, r.worst_exponent_per_s,
                     w.speed_rad_s / units::kRpmToRadPerS, w.load_torque_N_m,
                     w.misalignment_v_rad / units::kDegToRad);
        std::fflush(out);
        std::fprintf(stderr, "%s corrected=%d modes=%d states=%d: S %.4f worst %+.4f\n", d.name,
                     corrected, modes, states, r.index, r.worst_exponent_per_s);
      }
    }
  }
  std::fclose(out);
  return 0;
}
