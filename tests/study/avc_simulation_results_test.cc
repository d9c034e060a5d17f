// The results.json form of an `avc_simulation` study (ToJson(AvcSimulationStudyResults)) is a
// faithful image of the typed value: every field under its key, and the optional parts (the
// PID-alone level, the prediction, the sampled feedback's radius) only when set.

#include <gtest/gtest.h>

#include "design/study/results/avc_simulation.h"
#include "result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Strings = std::set<std::string>;

AvcSimulationStudyResults Base() {
  AvcSimulationStudyResults r;
  r.states = 46;
  r.steps_per_sample = 2;
  r.step_s = 2.5e-5;
  r.explicit_rate_bound_per_s = 1.5e4;
  r.estimator_window_s = 0.25;
  r.estimator_revolutions = 20;
  r.updates = 7;
  r.saturated_samples = 3;
  r.contact_samples = 1;
  r.peak_radius_m = 1.25e-4;
  r.peak_control_current_A = 0.75;
  return r;
}

TEST(AvcSimulationResults, TheAlwaysWrittenFieldsUnderTheirKeys) {
  const nlohmann::json j = AsWritten(ToJson(Base()));
  EXPECT_EQ(j, nlohmann::json::parse(R"({
      "states": 46, "steps_per_sample": 2, "step_s": 2.5e-5,
      "explicit_rate_bound_per_s": 1.5e4, "estimator_window_s": 0.25,
      "estimator_revolutions": 20, "updates": 7, "saturated_samples": 3,
      "contact_samples": 1, "peak_radius_m": 1.25e-4, "peak_control_current_A": 0.75})"));
}

TEST(AvcSimulationResults, TheOptionalPartsWhenSet) {
  AvcSimulationStudyResults r = Base();
  r.pid_alone_rms_vibration_m = 5e-5;
  r.sampled_feedback_spectral_radius = 0.875;
  AvcSimulationPrediction& p = r.prediction.emplace();
  p.spectral_radius_with_hold = 0.5;
  p.spectral_radius_continuous = 0.4375;
  p.converged_rms_vibration_m = 1e-6;
  p.converged_rms_current_A = 0.125;
  p.last_window_rms_vibration_m = 1.5e-6;
  p.last_window_vs_prediction_relative_to_pid = 0.03125;
  p.last_input_vs_prediction_relative = 0.0625;
  p.converged_rms_vibration_continuous_m = 2e-6;
  p.converged_rms_current_continuous_A = 0.1875;
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"states", "steps_per_sample", "step_s", "explicit_rate_bound_per_s",
                              "estimator_window_s", "estimator_revolutions", "updates",
                              "saturated_samples", "contact_samples", "peak_radius_m",
                              "peak_control_current_A", "pid_alone_rms_vibration_m", "prediction",
                              "sampled_feedback_spectral_radius"}));
  EXPECT_EQ(j["pid_alone_rms_vibration_m"], 5e-5);
  EXPECT_EQ(j["sampled_feedback_spectral_radius"], 0.875);
  EXPECT_EQ(j["prediction"], nlohmann::json::parse(R"({
      "spectral_radius_with_hold": 0.5, "spectral_radius_continuous": 0.4375,
      "converged_rms_vibration_m": 1e-6, "converged_rms_current_A": 0.125,
      "last_window_rms_vibration_m": 1.5e-6,
      "last_window_vs_prediction_relative_to_pid": 0.03125,
      "last_input_vs_prediction_relative": 0.0625,
      "converged_rms_vibration_continuous_m": 2e-6,
      "converged_rms_current_continuous_A": 0.1875})"));
}

}  // namespace
}  // namespace design::study
