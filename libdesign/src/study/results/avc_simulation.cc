#include "design/study/results/avc_simulation.h"

namespace design::study {

nlohmann::json ToJson(const AvcSimulationStudyResults& r) {
  nlohmann::json j;
  j["states"] = r.states;
  j["steps_per_sample"] = r.steps_per_sample;
  j["step_s"] = r.step_s;
  j["explicit_rate_bound_per_s"] = r.explicit_rate_bound_per_s;
  j["estimator_window_s"] = r.estimator_window_s;
  j["estimator_revolutions"] = r.estimator_revolutions;
  j["updates"] = r.updates;
  j["saturated_samples"] = r.saturated_samples;
  j["contact_samples"] = r.contact_samples;
  j["peak_radius_m"] = r.peak_radius_m;
  j["peak_control_current_A"] = r.peak_control_current_A;
  if (r.pid_alone_rms_vibration_m) j["pid_alone_rms_vibration_m"] = *r.pid_alone_rms_vibration_m;
  if (r.prediction) {
    const AvcSimulationPrediction& p = *r.prediction;
    j["prediction"] = {
        {"spectral_radius_with_hold", p.spectral_radius_with_hold},
        {"spectral_radius_continuous", p.spectral_radius_continuous},
        {"converged_rms_vibration_m", p.converged_rms_vibration_m},
        {"converged_rms_current_A", p.converged_rms_current_A},
        {"last_window_rms_vibration_m", p.last_window_rms_vibration_m},
        {"last_window_vs_prediction_relative_to_pid", p.last_window_vs_prediction_relative_to_pid},
        {"last_input_vs_prediction_relative", p.last_input_vs_prediction_relative},
        {"converged_rms_vibration_continuous_m", p.converged_rms_vibration_continuous_m},
        {"converged_rms_current_continuous_A", p.converged_rms_current_continuous_A}};
  }
  if (r.sampled_feedback_spectral_radius) {
    j["sampled_feedback_spectral_radius"] = *r.sampled_feedback_spectral_radius;
  }
  return j;
}

}  // namespace design::study
