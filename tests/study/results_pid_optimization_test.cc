// The results.json form of PidOptimizationStudyResults: a value built by hand must come out key
// for key (rounds from the robust driver's own round type, designs with and without their
// optional parts, a missing refined peak and bending floor as null, speeds in RPM checked
// against independent constants).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "design/study/results/pid_optimization.h"
#include "study/result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Set = std::set<std::string>;
using R = PidOptimizationStudyResults;
constexpr double kTwoPi = 2 * M_PI;

const Set kDesignKeys = {"kp_A_m",
                         "kd_A_s_m",
                         "ki_A_m_s",
                         "torsion_floor_per_s",
                         "bending_damping_floor",
                         "full_box",
                         "critical_set",
                         "peak_sensitivity",
                         "peak_sensitivity_refined",
                         "iso_14839_zone",
                         "min_bending_damping_ratio",
                         "kp_over_levitation_limit"};

R::Design PlainDesign() {
  R::Design d;
  d.kp_A_m = 15000;
  d.kd_A_s_m = 175;
  d.ki_A_m_s = 1000;
  d.torsion_floor_per_s = -0.049;
  d.full_box = {36, 2, 0.75, 0.01, {kTwoPi * 100.0 / 60.0, 5.0, 0.0, 0.0, 9.0}};
  d.critical_set_worst_exponent_per_s = -0.02;
  d.objective_F = -1.5;
  d.peak_sensitivity = 3.5;  // zone B
  d.min_bending_damping_ratio = 0.02;
  d.kp_over_levitation_limit = 1.25;
  return d;
}

R Sample() {
  R r;
  r.modes = 12;
  r.closed_loop_states = 30;
  r.levitation_limit_kp_A_m = 6000;
  r.method.algorithm = optimize::NloptAlgorithm::kCobyla;
  r.method.exponent_scale_per_s = 0.01;
  r.method.tie_break_weight = 0.01;
  r.method.starts = 4;
  r.method.max_evaluations_per_start = 60;
  r.method.agreement_tolerance_per_s = 1e-3;
  r.method.track_fraction = 0.05;
  R::Round round;
  round.round.round = 1;
  round.round.critical_points = 8;
  round.round.result.status = optimize::Status::kConverged;
  round.round.result.message = "converged";
  round.round.result.best_objective = -2.5;
  round.round.result.feasible = true;
  round.round.result.evaluations = 42;
  round.round.result.replayed = 7;
  round.round.result.wall_seconds = 1.5;
  round.round.x = {16000, 180, 900, 0.4};
  round.round.set_worst = -0.03;
  round.ki_free = true;
  round.full_box_worst_exponent_per_s = -0.025;
  round.full_box_S = 0.9;
  round.history = "history_round1.jsonl";
  round.amb_positions_m = {{"amb1", 0.4}};
  r.rounds = {round};
  r.optimised_round = 1;
  r.full_box_verifications = 2;
  r.verification_agreed = true;
  r.evaluations = 42;
  r.replayed = 7;
  r.critical_set = {{{kTwoPi * 200.0 / 60.0, 1.0, 0.0, 0.0, 0.0}, 20.5, 3}};
  r.thesis_design = PlainDesign();
  r.optimised_design = PlainDesign();
  R::Design& o = r.optimised_design;
  o.bending_damping_floor.found = true;
  o.bending_damping_floor.frequency_hz = 140.0;
  o.bending_damping_floor.damping_ratio = 0.01;
  o.bending_damping_floor.scaled_min_ratio = 0.0099;
  o.bending_damping_floor.scaled_max_ratio = 0.0101;
  o.peak_sensitivity_refined = R::RefinedPeak{{2.5, kTwoPi * 80.0, 3, true}, 1.25};
  o.placement = R::Placement{{{"amb1", 0.4}, {"amb2", 1.2}}, 6100};
  R::ImbalanceAmb amb{"amb1", {}};
  amb.peak.peak_current_A = 0.5;
  amb.peak.current_speed_rad_s = kTwoPi * 10.0;
  amb.peak.current_limit_A = 2.0;
  amb.peak.current_ratio = 0.25;
  amb.peak.peak_force_N = 100;
  amb.peak.force_speed_rad_s = kTwoPi * 20.0;
  amb.peak.force_limit_N = 445;
  amb.peak.force_ratio = 100.0 / 445;
  o.imbalance = R::Imbalance{true, 0.25, 100.0 / 445, 40, {amb}};
  R::FrequencyPlacement fp;
  fp.min_separation = 0.3;
  fp.result.min_separation = 0.3;
  fp.result.modes_considered = 5;
  fp.result.max_frequency_hz = 500;
  fp.result.message = "closest: mode 2";
  fp.result.worst.mode_frequency_hz = 90;
  fp.result.worst.damping_ratio = 0.04;
  fp.result.worst.order = 2;
  fp.result.worst.speed_rad_s = kTwoPi * 45.0;
  fp.result.worst.crossing = false;
  o.frequency_placement = fp;
  optimize::ConstraintReport c;
  c.name = "peak_sensitivity";
  c.value = 2.5;
  c.normalised = -0.1;
  c.active = true;
  c.violated = false;
  o.optimum = R::Optimum{{c}, optimize::Status::kMaxEvaluations};
  r.gain_map = R::GainMap{true, false, 36, 20, 12, "gain_map_full_box.csv"};
  r.wall_seconds = 12.5;
  return r;
}

TEST(PidOptimizationResults, EveryFieldIsWritten) {
  const nlohmann::json j = AsWritten(ToJson(Sample()));
  EXPECT_EQ(Keys(j),
            (Set{"model", "levitation_limit_kp_A_m", "method", "optimised_round", "rounds",
                 "full_box_verifications", "verification_agreed", "evaluations", "replayed",
                 "critical_set", "thesis_design", "optimised_design", "gain_map", "wall_seconds"}));
  EXPECT_EQ(j["model"], (nlohmann::json{{"modes", 12}, {"closed_loop_states", 30}}));
  EXPECT_EQ(j["levitation_limit_kp_A_m"], 6000.0);
  EXPECT_EQ(j["optimised_round"], 1);
  EXPECT_EQ(j["full_box_verifications"], 2);
  EXPECT_EQ(j["verification_agreed"], true);
  EXPECT_EQ(j["evaluations"], 42);
  EXPECT_EQ(j["replayed"], 7);
  EXPECT_EQ(j["wall_seconds"], 12.5);

  const nlohmann::json& m = j["method"];
  EXPECT_EQ(Keys(m),
            (Set{"driver", "why", "objective", "scheme", "starts", "max_evaluations_per_start",
                 "agreement_tolerance_per_s", "tracked_critical_points"}));
  EXPECT_EQ(m["driver"], "NLopt COBYLA");
  EXPECT_EQ(m["objective"],
            "F = worst_exponent / 0.010000 1/s + 0.010000 * peak_sensitivity (the tie-break on "
            "the torsion plateau)");
  EXPECT_EQ(m["starts"], 4);
  EXPECT_EQ(m["max_evaluations_per_start"], 60);
  EXPECT_EQ(m["agreement_tolerance_per_s"], 1e-3);
  EXPECT_NE(m["tracked_critical_points"].get<std::string>().find("within 0.05 (relative)"),
            std::string::npos);

  ASSERT_EQ(j["rounds"].size(), 1u);
  const nlohmann::json& rd = j["rounds"][0];
  EXPECT_EQ(Keys(rd),
            (Set{"round", "critical_points", "status", "message", "kp_A_m", "kd_A_s_m", "ki_A_m_s",
                 "objective_F", "feasible", "critical_set_worst_exponent_per_s",
                 "full_box_worst_exponent_per_s", "full_box_S", "evaluations", "replayed",
                 "optimise_seconds", "starts", "history", "amb_positions_m"}));
  EXPECT_EQ(rd["round"], 1);
  EXPECT_EQ(rd["critical_points"], 8);
  EXPECT_EQ(rd["status"], "converged");
  EXPECT_EQ(rd["message"], "converged");
  EXPECT_EQ(rd["kp_A_m"], 16000.0);
  EXPECT_EQ(rd["kd_A_s_m"], 180.0);
  EXPECT_EQ(rd["ki_A_m_s"], 900.0);
  EXPECT_EQ(rd["objective_F"], -2.5);
  EXPECT_EQ(rd["feasible"], true);
  EXPECT_EQ(rd["critical_set_worst_exponent_per_s"], -0.03);
  EXPECT_EQ(rd["full_box_worst_exponent_per_s"], -0.025);
  EXPECT_EQ(rd["full_box_S"], 0.9);
  EXPECT_EQ(rd["evaluations"], 42);
  EXPECT_EQ(rd["replayed"], 7);
  EXPECT_EQ(rd["optimise_seconds"], 1.5);
  EXPECT_EQ(rd["starts"], nlohmann::json::array());
  EXPECT_EQ(rd["history"], "history_round1.jsonl");
  EXPECT_EQ(rd["amb_positions_m"], (nlohmann::json{{"amb1", 0.4}}));

  ASSERT_EQ(j["critical_set"].size(), 1u);
  const nlohmann::json& cp = j["critical_set"][0];
  EXPECT_EQ(Keys(cp), (Set{"speed_rpm", "load_torque_N_m", "misalignment_deg",
                           "temperature_deviation_degF", "speed_rad_s", "case"}));
  EXPECT_NEAR(cp["speed_rpm"].get<double>(), 200.0, 1e-10);
  EXPECT_EQ(cp["speed_rad_s"], 20.5);
  EXPECT_EQ(cp["case"], 3);

  const nlohmann::json& t = j["thesis_design"];
  EXPECT_EQ(Keys(t), kDesignKeys);
  EXPECT_EQ(t["kp_A_m"], 15000.0);
  EXPECT_EQ(t["kd_A_s_m"], 175.0);
  EXPECT_EQ(t["ki_A_m_s"], 1000.0);
  EXPECT_EQ(t["torsion_floor_per_s"], -0.049);
  EXPECT_TRUE(t["bending_damping_floor"].is_null());
  EXPECT_TRUE(t["peak_sensitivity_refined"].is_null());
  EXPECT_EQ(Keys(t["full_box"]), (Set{"points", "unstable_points", "robust_stability_index_S",
                                      "worst_exponent_per_s", "worst_point"}));
  EXPECT_EQ(t["full_box"]["points"], 36);
  EXPECT_EQ(t["full_box"]["unstable_points"], 2);
  EXPECT_EQ(t["full_box"]["robust_stability_index_S"], 0.75);
  EXPECT_EQ(t["full_box"]["worst_exponent_per_s"], 0.01);
  EXPECT_NEAR(t["full_box"]["worst_point"]["speed_rpm"].get<double>(), 100.0, 1e-10);
  EXPECT_EQ(t["full_box"]["worst_point"]["load_torque_N_m"], 5.0);
  EXPECT_NEAR(t["full_box"]["worst_point"]["temperature_deviation_degF"].get<double>(), 16.2,
              1e-12);
  EXPECT_EQ(t["critical_set"],
            (nlohmann::json{{"worst_exponent_per_s", -0.02}, {"objective_F", -1.5}}));
  EXPECT_EQ(t["peak_sensitivity"], 3.5);
  EXPECT_EQ(t["iso_14839_zone"], "B");
  EXPECT_EQ(t["min_bending_damping_ratio"], 0.02);
  EXPECT_EQ(t["kp_over_levitation_limit"], 1.25);

  const nlohmann::json& o = j["optimised_design"];
  Set keys = kDesignKeys;
  keys.insert({"amb_positions_m", "levitation_limit_kp_A_m", "imbalance", "frequency_placement",
               "constraints", "status"});
  EXPECT_EQ(Keys(o), keys);
  const nlohmann::json& b = o["bending_damping_floor"];
  EXPECT_EQ(Keys(b), (Set{"frequency_Hz", "damping_ratio", "gain_scale",
                          "scaled_gains_damping_ratio_range", "at_floor"}));
  EXPECT_EQ(b["frequency_Hz"], 140.0);
  EXPECT_EQ(b["damping_ratio"], 0.01);
  EXPECT_EQ(b["gain_scale"], 2.0);
  EXPECT_EQ(b["scaled_gains_damping_ratio_range"], (nlohmann::json{0.0099, 0.0101}));
  EXPECT_EQ(b["at_floor"], true);  // moved by 2 %, within the 5 % tolerance
  const nlohmann::json& p = o["peak_sensitivity_refined"];
  EXPECT_EQ(Keys(p),
            (Set{"value", "frequency_Hz", "speed_rad_s", "axis", "iso_14839_zone", "at_grid_end"}));
  EXPECT_EQ(p["value"], 2.5);
  EXPECT_NEAR(p["frequency_Hz"].get<double>(), 80.0, 1e-12);
  EXPECT_EQ(p["speed_rad_s"], 1.25);
  EXPECT_EQ(p["axis"], 3);
  EXPECT_EQ(p["iso_14839_zone"], "A");
  EXPECT_EQ(p["at_grid_end"], true);
  EXPECT_EQ(o["amb_positions_m"], (nlohmann::json{{"amb1", 0.4}, {"amb2", 1.2}}));
  EXPECT_EQ(o["levitation_limit_kp_A_m"], 6100.0);
  const nlohmann::json& im = o["imbalance"];
  EXPECT_EQ(Keys(im),
            (Set{"nominal_loop_stable", "max_current_ratio", "max_force_ratio", "speeds", "ambs"}));
  EXPECT_EQ(im["nominal_loop_stable"], true);
  EXPECT_EQ(im["max_current_ratio"], 0.25);
  EXPECT_EQ(im["max_force_ratio"], 100.0 / 445);
  EXPECT_EQ(im["speeds"], 40);
  ASSERT_EQ(im["ambs"].size(), 1u);
  const nlohmann::json& a = im["ambs"][0];
  EXPECT_EQ(Keys(a), (Set{"name", "peak_current_A", "peak_current_speed_rpm", "current_limit_A",
                          "current_ratio", "peak_force_N", "peak_force_speed_rpm", "force_limit_N",
                          "force_ratio"}));
  EXPECT_EQ(a["name"], "amb1");
  EXPECT_EQ(a["peak_current_A"], 0.5);
  EXPECT_NEAR(a["peak_current_speed_rpm"].get<double>(), 600.0, 1e-10);
  EXPECT_EQ(a["current_limit_A"], 2.0);
  EXPECT_EQ(a["current_ratio"], 0.25);
  EXPECT_EQ(a["peak_force_N"], 100.0);
  EXPECT_NEAR(a["peak_force_speed_rpm"].get<double>(), 1200.0, 1e-9);
  EXPECT_EQ(a["force_limit_N"], 445.0);
  EXPECT_EQ(a["force_ratio"], 100.0 / 445);
  const nlohmann::json& f = o["frequency_placement"];
  EXPECT_EQ(Keys(f), (Set{"min_separation", "modes_considered", "max_frequency_Hz", "message",
                          "mode_frequency_Hz", "mode_damping_ratio", "order", "speed_rpm",
                          "crossing_in_band"}));
  EXPECT_EQ(f["min_separation"], 0.3);
  EXPECT_EQ(f["modes_considered"], 5);
  EXPECT_EQ(f["max_frequency_Hz"], 500.0);
  EXPECT_EQ(f["message"], "closest: mode 2");
  EXPECT_EQ(f["mode_frequency_Hz"], 90.0);
  EXPECT_EQ(f["mode_damping_ratio"], 0.04);
  EXPECT_EQ(f["order"], 2);
  EXPECT_NEAR(f["speed_rpm"].get<double>(), 2700.0, 1e-9);
  EXPECT_EQ(f["crossing_in_band"], false);
  ASSERT_EQ(o["constraints"].size(), 1u);
  EXPECT_EQ(o["constraints"][0], (nlohmann::json{{"name", "peak_sensitivity"},
                                                 {"value", 2.5},
                                                 {"normalised", -0.1},
                                                 {"active", true},
                                                 {"violated", false}}));
  EXPECT_EQ(o["status"], "max_evaluations");

  EXPECT_EQ(j["gain_map"], (nlohmann::json{{"over", "full_box"},
                                           {"verdict_only", false},
                                           {"designs", 36},
                                           {"stable_designs", 20},
                                           {"stable_feasible_designs", 12},
                                           {"table", "gain_map_full_box.csv"}}));
}

TEST(PidOptimizationResults, OptionalPartsFollowTheValue) {
  R r = Sample();
  r.method.track_fraction.reset();
  r.rounds[0].ki_free = false;
  r.rounds[0].amb_positions_m.clear();
  r.gain_map.reset();
  r.optimised_gains_at_baseline_positions = PlainDesign();
  // No mode qualified: the separation is +inf and the worst mode is not written.
  r.optimised_design.frequency_placement->result.min_separation =
      std::numeric_limits<double>::infinity();
  r.optimised_design.frequency_placement->min_separation = std::numeric_limits<double>::infinity();
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j).count("gain_map"), 0u);
  EXPECT_EQ(Keys(j["optimised_gains_at_baseline_positions"]), kDesignKeys);
  EXPECT_EQ(Keys(j["method"]).count("tracked_critical_points"), 0u);
  EXPECT_EQ(Keys(j["rounds"][0]).count("ki_A_m_s"), 0u);
  EXPECT_EQ(Keys(j["rounds"][0]).count("amb_positions_m"), 0u);
  const nlohmann::json& f = j["optimised_design"]["frequency_placement"];
  EXPECT_EQ(Keys(f), (Set{"min_separation", "modes_considered", "max_frequency_Hz", "message"}));
  EXPECT_TRUE(f["min_separation"].is_null());  // inf is written as null
}

}  // namespace
}  // namespace design::study
