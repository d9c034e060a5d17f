// The results.json form of an `avc` study (ToJson(AvcStudyResults)) is a faithful image of the
// typed value: the box's counts, the PID-alone worst levels, per weight σ ("inf" when a point
// has no steady state) and the worst converged levels — the coil drive's (voltage, slew rate,
// power, limit ratio) included, each under its own key — and the smallest robust weight (null
// when none).

#include <gtest/gtest.h>

#include <limits>

#include "design/study/results/avc.h"
#include "result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Strings = std::set<std::string>;
constexpr double kInf = std::numeric_limits<double>::infinity();

AvcStudyResults TwoWeights() {
  AvcStudyResults r;
  r.num_harmonics = 3;
  r.estimate = robust::AvcEstimate::kStandstillPlant;
  r.points = 40;
  r.truncation_not_settled_points = 2;
  r.weights = {{1.0, 1e-8}, {2.0, 1e-6}};
  robust::AvcBoxResult& s = r.summary;
  s.unsteady_points = 1;
  s.sigma = {kInf, 0.5};
  s.worst_rms_vibration_m = {1e-5, 2e-5};
  s.worst_peak_vibration_m = {3e-5, 4e-5};
  s.worst_rms_current_A = {0.125, 0.25};
  s.worst_peak_current_A = {0.375, 0.5};
  s.pid_worst_rms_vibration_m = 5e-5;
  s.pid_worst_peak_vibration_m = 6e-5;
  s.pid_worst_rms_current_A = 0.625;
  s.pid_worst_peak_current_A = 0.75;
  // Distinct values, so a field written under another's key shows.
  s.worst_peak_coil_voltage_V = {40.5, 41.5};
  s.worst_peak_slew_rate_A_s = {1500.0, 1600.0};
  s.worst_peak_coil_power_W = {120.25, 130.25};
  s.worst_amplifier_limit_ratio = {0.375, 0.4375};
  s.worst_peak_motional_voltage_V = {1.125, 1.25};
  s.pid_worst_peak_motional_voltage_V = 2.125;
  s.pid_worst_peak_coil_voltage_V = 60.5;
  s.pid_worst_peak_slew_rate_A_s = 2500.0;
  s.pid_worst_peak_coil_power_W = 210.75;
  s.pid_worst_amplifier_limit_ratio = 0.625;
  r.smallest_robust_effort_weight_m2_A2 = 1e-6;
  return r;
}

TEST(AvcResults, EveryFieldUnderItsKey) {
  const AvcStudyResults r = TwoWeights();
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"num_harmonics", "estimate", "points", "unsteady_points",
                              "truncation_not_settled_points", "pid_alone", "weights",
                              "smallest_robust_effort_weight_m2_A2"}));
  EXPECT_EQ(j["num_harmonics"], 3);
  EXPECT_EQ(j["estimate"], robust::ToString(robust::AvcEstimate::kStandstillPlant));
  EXPECT_EQ(j["points"], 40);
  EXPECT_EQ(j["unsteady_points"], 1);
  EXPECT_EQ(j["truncation_not_settled_points"], 2);
  const Strings levels{
      "worst_rms_vibration_m",   "worst_peak_vibration_m",      "worst_rms_current_A",
      "worst_peak_current_A",    "worst_peak_coil_voltage_V",   "worst_peak_slew_rate_A_per_s",
      "worst_peak_coil_power_W", "worst_amplifier_limit_ratio", "worst_peak_motional_voltage_V"};
  EXPECT_EQ(Keys(j["pid_alone"]), levels);
  Strings per_weight = levels;
  per_weight.insert({"performance_weight", "effort_weight_m2_A2", "sigma", "robustly_convergent"});
  ASSERT_EQ(j["weights"].size(), 2u);
  for (const nlohmann::json& w : j["weights"]) EXPECT_EQ(Keys(w), per_weight);
  EXPECT_EQ(j["pid_alone"], nlohmann::json::parse(R"({"worst_rms_vibration_m": 5e-5,
      "worst_peak_vibration_m": 6e-5, "worst_rms_current_A": 0.625,
      "worst_peak_current_A": 0.75, "worst_peak_coil_voltage_V": 60.5,
      "worst_peak_slew_rate_A_per_s": 2500.0, "worst_peak_coil_power_W": 210.75,
      "worst_amplifier_limit_ratio": 0.625, "worst_peak_motional_voltage_V": 2.125})"));
  EXPECT_EQ(j["weights"], nlohmann::json::parse(R"([
      {"performance_weight": 1.0, "effort_weight_m2_A2": 1e-8, "sigma": "inf",
       "robustly_convergent": false, "worst_rms_vibration_m": 1e-5,
       "worst_peak_vibration_m": 3e-5, "worst_rms_current_A": 0.125,
       "worst_peak_current_A": 0.375, "worst_peak_coil_voltage_V": 40.5,
       "worst_peak_slew_rate_A_per_s": 1500.0, "worst_peak_coil_power_W": 120.25,
       "worst_amplifier_limit_ratio": 0.375, "worst_peak_motional_voltage_V": 1.125},
      {"performance_weight": 2.0, "effort_weight_m2_A2": 1e-6, "sigma": 0.5,
       "robustly_convergent": true, "worst_rms_vibration_m": 2e-5,
       "worst_peak_vibration_m": 4e-5, "worst_rms_current_A": 0.25,
       "worst_peak_current_A": 0.5, "worst_peak_coil_voltage_V": 41.5,
       "worst_peak_slew_rate_A_per_s": 1600.0, "worst_peak_coil_power_W": 130.25,
       "worst_amplifier_limit_ratio": 0.4375, "worst_peak_motional_voltage_V": 1.25}])"));
  EXPECT_EQ(j["smallest_robust_effort_weight_m2_A2"], 1e-6);
}

TEST(AvcResults, NoRobustWeightIsNullAndTheEstimateIsNamed) {
  AvcStudyResults r = TwoWeights();
  r.smallest_robust_effort_weight_m2_A2 = std::numeric_limits<double>::quiet_NaN();
  r.estimate = robust::AvcEstimate::kNominalAtSpeed;
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_TRUE(j["smallest_robust_effort_weight_m2_A2"].is_null());
  EXPECT_EQ(j["estimate"], robust::ToString(robust::AvcEstimate::kNominalAtSpeed));
  EXPECT_NE(j["estimate"], robust::ToString(robust::AvcEstimate::kStandstillPlant));
}

}  // namespace
}  // namespace design::study
