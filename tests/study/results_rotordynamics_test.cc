// The results.json form of RotordynamicsStudyResults: a value built by hand must come out key
// for key (speeds and frequencies converted from rad/s with independent constants, a missing
// separation margin as null, the 1-based branch number), and an analysis that failed carries
// its message only.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "design/study/results/rotordynamics.h"
#include "study/result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Set = std::set<std::string>;
constexpr double kTwoPi = 2 * M_PI;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

RotordynamicsStudyResults Sample() {
  RotordynamicsStudyResults r;
  r.model = {60, 21, {"shaft", "tail"}, "2 AMBs as PD-equivalent bearings"};
  RotordynamicsStudyResults::Modes& m = r.modes.emplace();
  m.undamped_message = "10 modes";
  m.undamped_success = true;
  m.undamped_frequencies_rad_s = {kTwoPi * 10.0, kTwoPi * 25.0};
  m.damped_speed_rad_s = kTwoPi * 50.0;
  m.damped_message = "damped ok";
  RotordynamicsStudyResults::Campbell& c = r.campbell.emplace();
  c.message = "tracked";
  c.success = true;
  analysis::CriticalSpeed cs;
  cs.branch = 2;
  cs.order = 1;
  cs.speed_rad_s = kTwoPi * 40.0;
  cs.frequency_rad_s = kTwoPi * 40.0;
  cs.whirl = analysis::Whirl::kForward;
  cs.damping_ratio = 0.03;
  c.critical_speeds = {{cs, 12.5}, {cs, kNaN}};
  c.crossings_of_overdamped_branches_omitted = 3;
  RotordynamicsStudyResults::Unbalance& u = r.unbalance.emplace();
  u.message = "swept";
  u.success = true;
  analysis::ResponsePeak pk;
  pk.speed_rad_s = kTwoPi * 30.0;
  pk.amplitude = 2e-5;
  pk.amplification_factor = 4.0;
  pk.complete = true;
  u.peaks = {{"mid", {{pk, true, 20.0, 15.0}, {pk, true, 10.0, 15.0}}}, {"end", {{pk}}}};
  RotordynamicsStudyResults::Static& s = r.statics.emplace();
  s.speed_rad_s = kTwoPi * 5.0;
  s.load_cases = {{"gravity", "solved", true, 1e-4, 2e-4, 1e-12}, {"bad", "singular", false}};
  RotordynamicsStudyResults::Influence& f = s.influence_coefficients.emplace();
  f.coefficients.joints = {"A", "B"};
  f.coefficients.c_v = {0.5, -0.25};
  f.coefficients.c_w = {0.125, 1.0};
  f.coefficients.source = "computed: static solves";
  f.computed = true;
  return r;
}

TEST(RotordynamicsResults, EveryFieldIsWritten) {
  const nlohmann::json j = AsWritten(ToJson(Sample()));
  EXPECT_EQ(Keys(j), (Set{"model", "modes", "campbell", "unbalance", "static"}));
  EXPECT_EQ(Keys(j["model"]), (Set{"dofs", "nodes", "segments", "ambs"}));
  EXPECT_EQ(j["model"]["dofs"], 60);
  EXPECT_EQ(j["model"]["nodes"], 21);
  EXPECT_EQ(j["model"]["segments"], (nlohmann::json{"shaft", "tail"}));
  EXPECT_EQ(j["model"]["ambs"], "2 AMBs as PD-equivalent bearings");

  const nlohmann::json& m = j["modes"];
  EXPECT_EQ(Keys(m), (Set{"undamped_message", "undamped_frequencies_Hz", "damped_speed_rpm",
                          "damped_message"}));
  EXPECT_EQ(m["undamped_message"], "10 modes");
  ASSERT_EQ(m["undamped_frequencies_Hz"].size(), 2u);
  EXPECT_NEAR(m["undamped_frequencies_Hz"][0].get<double>(), 10.0, 1e-12);
  EXPECT_NEAR(m["undamped_frequencies_Hz"][1].get<double>(), 25.0, 1e-12);
  EXPECT_NEAR(m["damped_speed_rpm"].get<double>(), 3000.0, 1e-9);
  EXPECT_EQ(m["damped_message"], "damped ok");

  const nlohmann::json& c = j["campbell"];
  EXPECT_EQ(Keys(c),
            (Set{"message", "critical_speeds", "crossings_of_overdamped_branches_omitted"}));
  EXPECT_EQ(c["message"], "tracked");
  EXPECT_EQ(c["crossings_of_overdamped_branches_omitted"], 3);
  ASSERT_EQ(c["critical_speeds"].size(), 2u);
  const nlohmann::json& cs = c["critical_speeds"][0];
  EXPECT_EQ(Keys(cs), (Set{"branch", "order", "speed_rpm", "frequency_Hz", "whirl", "damping_ratio",
                           "separation_margin_percent"}));
  EXPECT_EQ(cs["branch"], 3);  // 0-based 2, written 1-based
  EXPECT_EQ(cs["order"], 1);
  EXPECT_NEAR(cs["speed_rpm"].get<double>(), 2400.0, 1e-9);
  EXPECT_NEAR(cs["frequency_Hz"].get<double>(), 40.0, 1e-12);
  EXPECT_EQ(cs["whirl"], "forward");
  EXPECT_EQ(cs["damping_ratio"], 0.03);
  EXPECT_EQ(cs["separation_margin_percent"], 12.5);
  EXPECT_TRUE(c["critical_speeds"][1]["separation_margin_percent"].is_null());

  const nlohmann::json& u = j["unbalance"];
  EXPECT_EQ(Keys(u), (Set{"message", "peaks"}));
  EXPECT_EQ(Keys(u["peaks"]), (Set{"mid", "end"}));
  const nlohmann::json& p = u["peaks"]["mid"][0];
  EXPECT_EQ(Keys(p),
            (Set{"speed_rpm", "amplitude_m", "amplification_factor", "half_power_points_complete",
                 "separation_margin_percent", "api_617_required_margin_percent", "meets_api_617"}));
  EXPECT_NEAR(p["speed_rpm"].get<double>(), 1800.0, 1e-9);
  EXPECT_EQ(p["amplitude_m"], 2e-5);
  EXPECT_EQ(p["amplification_factor"], 4.0);
  EXPECT_EQ(p["half_power_points_complete"], true);
  EXPECT_EQ(p["separation_margin_percent"], 20.0);
  EXPECT_EQ(p["api_617_required_margin_percent"], 15.0);
  EXPECT_EQ(p["meets_api_617"], true);
  EXPECT_EQ(u["peaks"]["mid"][1]["meets_api_617"], false);  // 10 % < 15 %
  EXPECT_EQ(Keys(u["peaks"]["end"][0]), (Set{"speed_rpm", "amplitude_m", "amplification_factor",
                                             "half_power_points_complete"}));

  const nlohmann::json& s = j["static"];
  EXPECT_EQ(Keys(s), (Set{"speed_rpm", "load_cases", "influence_coefficients"}));
  EXPECT_NEAR(s["speed_rpm"].get<double>(), 300.0, 1e-10);
  ASSERT_EQ(s["load_cases"].size(), 2u);
  EXPECT_EQ(Keys(s["load_cases"][0]),
            (Set{"name", "message", "max_abs_v_m", "max_abs_w_m", "relative_residual"}));
  EXPECT_EQ(s["load_cases"][0]["name"], "gravity");
  EXPECT_EQ(s["load_cases"][0]["message"], "solved");
  EXPECT_EQ(s["load_cases"][0]["max_abs_v_m"], 1e-4);
  EXPECT_EQ(s["load_cases"][0]["max_abs_w_m"], 2e-4);
  EXPECT_EQ(s["load_cases"][0]["relative_residual"], 1e-12);
  EXPECT_EQ(Keys(s["load_cases"][1]), (Set{"name", "message"}));
  const nlohmann::json& f = s["influence_coefficients"];
  EXPECT_EQ(Keys(f), (Set{"joints", "c_v", "c_w", "source", "computed"}));
  EXPECT_EQ(f["joints"], (nlohmann::json{"A", "B"}));
  EXPECT_EQ(f["c_v"], (nlohmann::json{0.5, -0.25}));
  EXPECT_EQ(f["c_w"], (nlohmann::json{0.125, 1.0}));
  EXPECT_EQ(f["source"], "computed: static solves");
  EXPECT_EQ(f["computed"], true);
}

TEST(RotordynamicsResults, FailedAnalysesCarryTheirMessageOnly) {
  RotordynamicsStudyResults r = Sample();
  r.model.ambs.clear();
  r.modes->undamped_success = false;
  r.campbell->success = false;
  r.unbalance->success = false;
  r.statics->influence_coefficients->error = "no joints";
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j["model"]), (Set{"dofs", "nodes", "segments"}));
  EXPECT_EQ(Keys(j["modes"]), (Set{"undamped_message"}));
  EXPECT_EQ(Keys(j["campbell"]), (Set{"message"}));
  EXPECT_EQ(Keys(j["unbalance"]), (Set{"message"}));
  EXPECT_EQ(j["static"]["influence_coefficients"], (nlohmann::json{{"error", "no joints"}}));
  r.modes.reset();
  r.campbell.reset();
  r.unbalance.reset();
  r.statics.reset();
  EXPECT_EQ(Keys(ToJson(r)), (Set{"model"}));
}

}  // namespace
}  // namespace design::study
