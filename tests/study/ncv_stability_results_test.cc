// The results.json form of an `ncv_stability` study (ToJson(NcvStabilityStudyResults)) is a
// faithful image of the typed value: the model, the whirl onsets by damper value, and each map
// with its combination speeds and slices (the y axis named by what it is: misalignment in
// degrees or the torque fraction).

#include <gtest/gtest.h>

#include "design/study/results/ncv_stability.h"
#include "result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Strings = std::set<std::string>;

NcvStabilityStudyResults ModelOnly() {
  NcvStabilityStudyResults r;
  r.model.bending_frequency_1 = 0.95;
  r.model.bending_frequency_2 = 3.75;
  r.model.torsion_frequency = 1.5;
  r.model.torsion_stiffness = 0.004;
  r.model.max_torque = 0.02;
  r.model.num_modes = 9;
  r.model.coordinate_names = {"v1_1", "phi"};
  r.static_windup_at_max_torque_rad = 5.0;
  return r;
}

TEST(NcvStabilityResults, TheModelAloneWhenNoSweepRan) {
  const nlohmann::json j = AsWritten(ToJson(ModelOnly()));
  EXPECT_EQ(Keys(j), (Strings{"model"}));
  const nlohmann::json& m = j["model"];
  EXPECT_EQ(Keys(m), (Strings{"bending_frequency_1", "bending_frequency_2", "torsion_frequency",
                              "torsion_stiffness", "max_torque", "static_windup_at_max_torque_rad",
                              "num_modes", "coordinates", "note"}));
  EXPECT_EQ(m["bending_frequency_1"], 0.95);
  EXPECT_EQ(m["bending_frequency_2"], 3.75);
  EXPECT_EQ(m["torsion_frequency"], 1.5);
  EXPECT_EQ(m["torsion_stiffness"], 0.004);
  EXPECT_EQ(m["max_torque"], 0.02);
  EXPECT_EQ(m["static_windup_at_max_torque_rad"], 5.0);
  EXPECT_EQ(m["num_modes"], 9);
  EXPECT_EQ(m["coordinates"], (std::vector<std::string>{"v1_1", "phi"}));
  EXPECT_TRUE(m["note"].is_string());
}

TEST(NcvStabilityResults, WhirlOnsetsAndMapsUnderTheirKeys) {
  NcvStabilityStudyResults r = ModelOnly();
  r.whirl = {{0.0, 1.25, 1.5, 0.95}, {0.003, 1.75, 1.8, 1.2}};
  NcvMapResults& a = r.maps["fig3_3"];
  a.title = "misalignment map";
  a.speed_points = 120;
  a.combination_speeds = {{1.1, 2, true, "(f1_fw + f_phi)/2"}, {0.7, 1, false, "f2 - f1"}};
  NcvMapSlice& s = a.slices.emplace_back();
  s.csv = "fig3_3_cd0_tau0.csv";
  s.damper_cd = 0.0;
  s.torque_fraction = 0.5;
  NcvMapLine& l = s.lines.emplace_back();
  l.misalignment_deg = 4.0;
  l.unstable_intervals = {{1.0, 1.2, 0.95, 1.25, 3}};
  s.lines.emplace_back().misalignment_deg = 8.0;  // stable throughout: no interval
  NcvMapResults& b = r.maps["fig3_6"];
  b.title = "torque map";
  b.speed_points = 40;
  NcvMapSlice& t = b.slices.emplace_back();
  t.csv = "fig3_6_cd0.003_mis2deg.csv";
  t.damper_cd = 0.003;
  t.misalignment_deg = 2.0;
  t.lines.emplace_back().torque_fraction = 0.25;

  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"model", "whirl", "maps"}));
  EXPECT_EQ(
      j["whirl"],
      (nlohmann::json{
          {"cd_0",
           {{"whirl_speed_mode1", 1.25}, {"closed_form_mode1", 1.5}, {"thesis_eq3_27", 0.95}}},
          {"cd_0.003",
           {{"whirl_speed_mode1", 1.75}, {"closed_form_mode1", 1.8}, {"thesis_eq3_27", 1.2}}}}));
  EXPECT_EQ(Keys(j["maps"]), (Strings{"fig3_3", "fig3_6"}));
  const nlohmann::json& ja = j["maps"]["fig3_3"];
  EXPECT_EQ(Keys(ja), (Strings{"title", "speed_points", "combination_speeds", "slices"}));
  EXPECT_EQ(ja["title"], "misalignment map");
  EXPECT_EQ(ja["speed_points"], 120);
  EXPECT_EQ(ja["combination_speeds"],
            nlohmann::json::parse(R"([{"speed": 1.1, "harmonic": 2, "sum": true,
                                        "label": "(f1_fw + f_phi)/2"},
                                       {"speed": 0.7, "harmonic": 1, "sum": false,
                                        "label": "f2 - f1"}])"));
  EXPECT_EQ(ja["slices"], nlohmann::json::parse(R"([{
      "csv": "fig3_3_cd0_tau0.csv", "damper_cd": 0.0, "torque_fraction": 0.5,
      "lines": [
        {"misalignment_deg": 4.0,
         "unstable_intervals": [{"first_unstable": 1.0, "last_unstable": 1.2,
                                 "lower_edge": 0.95, "upper_edge": 1.25, "points": 3}]},
        {"misalignment_deg": 8.0, "unstable_intervals": []}]}])"));
  const nlohmann::json& jb = j["maps"]["fig3_6"];
  EXPECT_EQ(jb["combination_speeds"], nlohmann::json::array());
  EXPECT_EQ(jb["slices"], nlohmann::json::parse(R"([{
      "csv": "fig3_6_cd0.003_mis2deg.csv", "damper_cd": 0.003, "misalignment_deg": 2.0,
      "lines": [{"torque_fraction": 0.25, "unstable_intervals": []}]}])"));
}

TEST(NcvStabilityResults, ShortestGNamesNumbersAsPrintfG) {
  EXPECT_EQ(ShortestG(0.0), "0");
  EXPECT_EQ(ShortestG(0.003), "0.003");
  EXPECT_EQ(ShortestG(1e-7), "1e-07");
  EXPECT_EQ(ShortestG(2.5), "2.5");
}

}  // namespace
}  // namespace design::study
