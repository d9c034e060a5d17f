// The results.json form of an `amb_ncv_robust` study (ToJson(AmbNcvRobustStudyResults)) is a
// faithful image of the typed value: the model (frequencies held in rad/s, written in Hz), the
// modal summary, the design point over the box with its worst point in study units, and the
// variants, the gain map's robust region and the traced boundary only when the study has them.

#include <gtest/gtest.h>

#include <cmath>

#include "design/study/results/amb_ncv_robust.h"
#include "result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Strings = std::set<std::string>;

robust::DrivelineOperatingPoint Point(double rpm) {
  robust::DrivelineOperatingPoint p;
  p.speed_rad_s = rpm * 2 * M_PI / 60;
  p.load_torque_N_m = 400;
  p.misalignment_v_rad = 3 * M_PI / 180;
  p.temperature_deviation_K = 50;
  return p;
}

AmbNcvRobustStudyResults DesignPointOnly() {
  AmbNcvRobustStudyResults r;
  r.fe_dofs = 120;
  r.modes = 12;
  r.highest_retained_frequency_rad_s = 2 * M_PI * 500;
  r.first_truncated_frequency_rad_s = 2 * M_PI * 640;
  r.closed_loop_states = 30;
  r.table_4_6 = {{"bending", 21.5, 0.125}, {"torsion", 60.25, 0.0625}};
  r.levitation_limit_kp_A_m = 3500;
  r.design_pid.kp_A_m = 15000;
  r.design_pid.kd_A_s_m = 175;
  r.design_pid.ki_A_m_s = 1000;
  r.design_points = 24;
  r.design_stability.unstable_count = 2;
  r.design_stability.index = 0.875;
  r.design_stability.worst_exponent_per_s = 0.5;
  r.design_worst_point = Point(4815);
  return r;
}

TEST(AmbNcvRobustResults, TheModelTheModesAndTheDesignPointUnderTheirKeys) {
  const AmbNcvRobustStudyResults r = DesignPointOnly();
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"model", "table_4_6", "levitation_limit_kp_A_m", "design_point"}));
  const nlohmann::json& m = j["model"];
  EXPECT_EQ(Keys(m), (Strings{"fe_dofs", "modes", "highest_retained_frequency_Hz",
                              "first_truncated_frequency_Hz", "closed_loop_states"}));
  EXPECT_EQ(m["fe_dofs"], 120);
  EXPECT_EQ(m["modes"], 12);
  EXPECT_NEAR(m["highest_retained_frequency_Hz"].get<double>(), 500, 1e-12);
  EXPECT_NEAR(m["first_truncated_frequency_Hz"].get<double>(), 640, 1e-12);
  EXPECT_EQ(m["closed_loop_states"], 30);
  EXPECT_EQ(j["table_4_6"], nlohmann::json::parse(R"([
      {"kind": "bending", "frequency_Hz": 21.5, "damping_ratio": 0.125},
      {"kind": "torsion", "frequency_Hz": 60.25, "damping_ratio": 0.0625}])"));
  EXPECT_EQ(j["levitation_limit_kp_A_m"], 3500.0);
  const nlohmann::json& d = j["design_point"];
  EXPECT_EQ(Keys(d), (Strings{"kp_A_m", "kd_A_s_m", "ki_A_m_s", "points", "unstable_points",
                              "robust_stability_index_S", "worst_exponent_per_s", "worst_point"}));
  EXPECT_EQ(d["kp_A_m"], 15000.0);
  EXPECT_EQ(d["kd_A_s_m"], 175.0);
  EXPECT_EQ(d["ki_A_m_s"], 1000.0);
  EXPECT_EQ(d["points"], 24);
  EXPECT_EQ(d["unstable_points"], 2);
  EXPECT_EQ(d["robust_stability_index_S"], 0.875);
  EXPECT_EQ(d["worst_exponent_per_s"], 0.5);
  const nlohmann::json& w = d["worst_point"];
  EXPECT_EQ(Keys(w), (Strings{"speed_rpm", "load_torque_N_m", "misalignment_deg",
                              "temperature_deviation_degF"}));
  EXPECT_NEAR(w["speed_rpm"].get<double>(), 4815, 1e-9);
  EXPECT_EQ(w["load_torque_N_m"], 400.0);
  EXPECT_NEAR(w["misalignment_deg"].get<double>(), 3, 1e-12);
  EXPECT_NEAR(w["temperature_deviation_degF"].get<double>(), 90, 1e-12);
}

TEST(AmbNcvRobustResults, VariantsGainMapAndRobustRegionWhenPresent) {
  AmbNcvRobustStudyResults r = DesignPointOnly();
  AmbNcvVariantResult v;
  v.label = "sensor offset 5.000000 mm";
  v.modes = 12;
  v.sensor_offset_m = 0.005;
  v.highest_retained_frequency_Hz = 480;
  v.levitation_limit_kp_A_m = 3600;
  v.stability.index = 0.75;
  v.stability.unstable_count = 4;
  v.stability.worst_exponent_per_s = 1.5;
  v.worst_point = Point(2000);
  r.variants = std::vector<AmbNcvVariantResult>{v};
  r.gain_map = AmbNcvGainMapRegion{16, 3, {8000, 20000}, {100, 300}};
  r.robust_region = std::vector<AmbNcvRobustRow>{{8000, {{100, 200}, {250, 300}}}, {20000, {}}};
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"model", "table_4_6", "levitation_limit_kp_A_m", "design_point",
                              "variants", "gain_map", "robust_region"}));
  ASSERT_EQ(j["variants"].size(), 1u);
  const nlohmann::json& jv = j["variants"][0];
  EXPECT_EQ(Keys(jv),
            (Strings{"variant", "modes", "sensor_offset_mm", "highest_retained_frequency_Hz",
                     "levitation_limit_kp_A_m", "robust_stability_index_S", "unstable_points",
                     "worst_exponent_per_s", "worst_point"}));
  EXPECT_EQ(jv["variant"], "sensor offset 5.000000 mm");
  EXPECT_EQ(jv["modes"], 12);
  EXPECT_NEAR(jv["sensor_offset_mm"].get<double>(), 5, 1e-12);
  EXPECT_EQ(jv["highest_retained_frequency_Hz"], 480.0);
  EXPECT_EQ(jv["levitation_limit_kp_A_m"], 3600.0);
  EXPECT_EQ(jv["robust_stability_index_S"], 0.75);
  EXPECT_EQ(jv["unstable_points"], 4);
  EXPECT_EQ(jv["worst_exponent_per_s"], 1.5);
  EXPECT_NEAR(jv["worst_point"]["speed_rpm"].get<double>(), 2000, 1e-9);
  EXPECT_EQ(j["gain_map"], nlohmann::json::parse(R"({"designs": 16, "robust_designs": 3,
      "kp_A_m": [8000, 20000], "kd_A_s_m": [100, 300]})"));
  EXPECT_EQ(j["robust_region"], nlohmann::json::parse(R"([
      {"kp_A_m": 8000, "kd_intervals_A_s_m": [[100, 200], [250, 300]]},
      {"kp_A_m": 20000, "kd_intervals_A_s_m": []}])"));
}

TEST(AmbNcvRobustResults, AGainMapWithoutRobustDesignsHasNoIntervals) {
  AmbNcvRobustStudyResults r = DesignPointOnly();
  r.gain_map = AmbNcvGainMapRegion{16, 0, {HUGE_VAL, -HUGE_VAL}, {HUGE_VAL, -HUGE_VAL}};
  EXPECT_EQ(AsWritten(ToJson(r))["gain_map"],
            nlohmann::json::parse(R"({"designs": 16, "robust_designs": 0})"));
}

}  // namespace
}  // namespace design::study
