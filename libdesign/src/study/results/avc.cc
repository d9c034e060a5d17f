#include "design/study/results/avc.h"

#include <cmath>

namespace design::study {

nlohmann::json ToJson(const AvcStudyResults& r) {
  const robust::AvcBoxResult& s = r.summary;
  nlohmann::json j;
  j["num_harmonics"] = r.num_harmonics;
  j["estimate"] = robust::ToString(r.estimate);
  j["points"] = r.points;
  j["unsteady_points"] = s.unsteady_points;
  j["truncation_not_settled_points"] = r.truncation_not_settled_points;
  j["pid_alone"] = {{"worst_rms_vibration_m", s.pid_worst_rms_vibration_m},
                    {"worst_peak_vibration_m", s.pid_worst_peak_vibration_m},
                    {"worst_rms_current_A", s.pid_worst_rms_current_A},
                    {"worst_peak_current_A", s.pid_worst_peak_current_A},
                    {"worst_peak_coil_voltage_V", s.pid_worst_peak_coil_voltage_V},
                    {"worst_peak_slew_rate_A_per_s", s.pid_worst_peak_slew_rate_A_s},
                    {"worst_peak_coil_power_W", s.pid_worst_peak_coil_power_W},
                    {"worst_amplifier_limit_ratio", s.pid_worst_amplifier_limit_ratio},
                    {"worst_peak_motional_voltage_V", s.pid_worst_peak_motional_voltage_V}};
  nlohmann::json weights = nlohmann::json::array();
  for (std::size_t w = 0; w < r.weights.size(); ++w) {
    const robust::AvcWeights& aw = r.weights[w];
    weights.push_back(
        {{"performance_weight", aw.performance},
         {"effort_weight_m2_A2", aw.effort},
         {"sigma", std::isfinite(s.sigma[w]) ? nlohmann::json(s.sigma[w]) : nlohmann::json("inf")},
         {"robustly_convergent", s.sigma[w] < 1.0},
         {"worst_rms_vibration_m", s.worst_rms_vibration_m[w]},
         {"worst_peak_vibration_m", s.worst_peak_vibration_m[w]},
         {"worst_rms_current_A", s.worst_rms_current_A[w]},
         {"worst_peak_current_A", s.worst_peak_current_A[w]},
         {"worst_peak_coil_voltage_V", s.worst_peak_coil_voltage_V[w]},
         {"worst_peak_slew_rate_A_per_s", s.worst_peak_slew_rate_A_s[w]},
         {"worst_peak_coil_power_W", s.worst_peak_coil_power_W[w]},
         {"worst_amplifier_limit_ratio", s.worst_amplifier_limit_ratio[w]},
         {"worst_peak_motional_voltage_V", s.worst_peak_motional_voltage_V[w]}});
  }
  j["weights"] = weights;
  j["smallest_robust_effort_weight_m2_A2"] =
      std::isfinite(r.smallest_robust_effort_weight_m2_A2)
          ? nlohmann::json(r.smallest_robust_effort_weight_m2_A2)
          : nlohmann::json(nullptr);
  return j;
}

}  // namespace design::study
