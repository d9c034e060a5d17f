// The results.json form of DesignOptimizationStudyResults: a value built by hand must come out
// key for key — the optimisation's keys at the top level, the critical-set loop from the robust
// driver's own result, the Pareto levels and references, the sensitivity with non-finite values
// as null — and each part present exactly when set.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "design/study/results/design_optimization.h"
#include "study/result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Set = std::set<std::string>;
using R = DesignOptimizationStudyResults;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

parametric::NamedValue Value(const std::string& name, double v, bool ok) {
  return {name, "1/s", {v, ok, ok ? "at mode 3" : "failed"}};
}

R::Optimisation Optimisation() {
  R::Optimisation o;
  o.driver = optimize::Driver::kIpopt;
  o.difference_step = 1e-6;
  o.result.status = optimize::Status::kConverged;
  o.result.message = "done";
  o.result.feasible = true;
  optimize::ConstraintReport c;
  c.name = "g";
  c.value = -1.0;
  o.result.constraints = {c};
  o.evaluations = 30;
  o.replayed = 4;
  o.wall_seconds = 2.5;
  parametric::DesignVariable v;
  v.name = "kp";
  v.kind = parametric::VariableKind::kProportionalGain;
  v.lower = 1000;
  v.upper = 30000;
  R::Variable at_optimum{v, 15000, 30000.0, "upper"};
  R::Variable unset{v, 15000};
  unset.variable.name = "kp2";
  o.variables = {at_optimum, unset};
  o.torsion_floor_per_s = -0.049;
  robust::BendingDampingFloor f;
  f.found = true;
  f.frequency_hz = 140;
  f.damping_ratio = 0.01;
  f.scaled_min_ratio = 0.005;
  f.scaled_max_ratio = 0.02;
  o.bending_damping_floor = f;
  o.baseline = {Value("worst", -0.02, true)};
  o.optimum = {Value("worst", kNaN, false)};
  return o;
}

TEST(DesignOptimizationResults, OptimisationAtTheTopLevel) {
  R r;
  r.optimisation = Optimisation();
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Set{"driver", "status", "message", "feasible", "evaluations", "replayed",
                          "variables", "torsion_floor_per_s", "bending_damping_floor", "baseline",
                          "optimum", "constraints", "starts", "wall_seconds"}));
  EXPECT_EQ(j["driver"], "Ipopt (central differences, step 0.000001 scaled)");
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["message"], "done");
  EXPECT_EQ(j["feasible"], true);
  EXPECT_EQ(j["evaluations"], 30);
  EXPECT_EQ(j["replayed"], 4);
  EXPECT_EQ(j["wall_seconds"], 2.5);
  EXPECT_EQ(j["torsion_floor_per_s"], -0.049);
  EXPECT_EQ(j["bending_damping_floor"]["at_floor"], false);  // the gains move it 2-fold
  EXPECT_EQ(j["bending_damping_floor"]["scaled_gains_damping_ratio_range"],
            (nlohmann::json{0.005, 0.02}));
  EXPECT_EQ(j["bending_damping_floor"]["frequency_Hz"], 140.0);
  ASSERT_EQ(j["variables"].size(), 2u);
  EXPECT_EQ(j["variables"][0], (nlohmann::json{{"name", "kp"},
                                               {"kind", "kp"},
                                               {"unit", "A/m"},
                                               {"lower", 1000.0},
                                               {"upper", 30000.0},
                                               {"baseline", 15000.0},
                                               {"optimum", 30000.0},
                                               {"at_bound", "upper"}}));
  EXPECT_EQ(Keys(j["variables"][1]), (Set{"name", "kind", "unit", "lower", "upper", "baseline"}));
  EXPECT_EQ(j["baseline"]["worst"]["value"], -0.02);
  EXPECT_EQ(j["baseline"]["worst"]["where"], "at mode 3");
  EXPECT_TRUE(j["optimum"]["worst"]["value"].is_null());
  EXPECT_EQ(j["optimum"]["worst"]["ok"], false);
  EXPECT_EQ(j["constraints"][0]["name"], "g");
  EXPECT_EQ(j["starts"], nlohmann::json::array());

  r.optimisation->driver = optimize::Driver::kNlopt;
  r.optimisation->torsion_floor_per_s.reset();
  r.optimisation->bending_damping_floor.reset();
  const nlohmann::json k = ToJson(r);
  EXPECT_EQ(k["driver"], "NLopt COBYLA");
  EXPECT_EQ(Keys(k).count("torsion_floor_per_s") + Keys(k).count("bending_damping_floor"), 0u);
}

TEST(DesignOptimizationResults, CriticalSet) {
  R r;
  r.optimisation = Optimisation();
  R::CriticalSet& c = r.critical_set.emplace();
  c.result.status = parametric::RobustDesignResult::Status::kAgreed;
  c.result.message = "agreed in round 2";
  c.result.verifications = 3;
  c.result.start.worst = 0.02;
  parametric::RobustRound round;
  round.round = 1;
  round.critical_points = 4;
  round.result.status = optimize::Status::kMaxEvaluations;
  round.result.feasible = false;
  round.result.evaluations = 11;
  round.result.replayed = 2;
  round.result.wall_seconds = 0.5;
  round.x = {1.0, 2.0};
  round.set_worst = -0.01;
  round.verification.worst = -0.005;
  round.verification.points = {{1.0, 0, 0}, {2.0, 1, 0}};
  c.result.rounds = {round, round};
  c.result.rounds[1].round = 2;
  c.result.best_round = 1;
  c.result.final_set = {{2 * M_PI * 100.0 / 60.0, 2, 1}};
  c.round_histories = {"h1.jsonl", "h2.jsonl"};
  c.agreement_tolerance = 1e-3;
  c.track_fraction = 0.05;
  const nlohmann::json j = AsWritten(ToJson(r))["critical_set"];
  EXPECT_EQ(Keys(j), (Set{"status", "message", "agreed", "agreement_tolerance", "verifications",
                          "start_full_grid_worst", "best_round", "rounds", "final_set",
                          "tracked_critical_points"}));
  EXPECT_EQ(j["status"], "agreed");
  EXPECT_EQ(j["message"], "agreed in round 2");
  EXPECT_EQ(j["agreed"], true);
  EXPECT_EQ(j["agreement_tolerance"], 1e-3);
  EXPECT_EQ(j["verifications"], 3);
  EXPECT_EQ(j["start_full_grid_worst"], 0.02);
  EXPECT_EQ(j["best_round"], 2);  // rounds[best_round].round
  ASSERT_EQ(j["rounds"].size(), 2u);
  const nlohmann::json& rd = j["rounds"][1];
  EXPECT_EQ(Keys(rd), (Set{"round", "critical_points", "status", "feasible", "x",
                           "critical_set_worst", "full_grid_worst", "full_grid_points",
                           "evaluations", "replayed", "optimise_seconds", "starts", "history"}));
  EXPECT_EQ(rd["round"], 2);
  EXPECT_EQ(rd["critical_points"], 4);
  EXPECT_EQ(rd["status"], "max_evaluations");
  EXPECT_EQ(rd["feasible"], false);
  EXPECT_EQ(rd["x"], (nlohmann::json{1.0, 2.0}));
  EXPECT_EQ(rd["critical_set_worst"], -0.01);
  EXPECT_EQ(rd["full_grid_worst"], -0.005);
  EXPECT_EQ(rd["full_grid_points"], 2);
  EXPECT_EQ(rd["evaluations"], 11);
  EXPECT_EQ(rd["replayed"], 2);
  EXPECT_EQ(rd["optimise_seconds"], 0.5);
  EXPECT_EQ(rd["history"], "h2.jsonl");
  ASSERT_EQ(j["final_set"].size(), 1u);
  EXPECT_NEAR(j["final_set"][0]["speed_rpm"].get<double>(), 100.0, 1e-10);
  EXPECT_EQ(j["final_set"][0]["case"], 2);
  EXPECT_EQ(j["final_set"][0]["model_index"], 1);
  EXPECT_NE(j["tracked_critical_points"].get<std::string>().find("within 0.05 (relative)"),
            std::string::npos);
}

TEST(DesignOptimizationResults, Pareto) {
  R r;
  R::Pareto& p = r.pareto.emplace();
  p.objective = "mass_kg";
  p.second = "margin";
  p.second_maximized = true;
  p.variables = {"a", "b"};
  p.verify_evaluators = std::vector<std::string>{"margin_fine"};
  p.unverified_levels = 1;
  p.baseline = {Value("mass_kg", 10.0, true)};
  parametric::ParetoPoint q;
  q.level = 0.5;
  q.objective = 9.0;
  q.second = 0.6;
  q.feasible = true;
  q.dominated = false;
  q.solution.result.status = optimize::Status::kConverged;
  q.solution.result.evaluations = 20;
  q.solution.result.replayed = 3;
  q.solution.best_values = {1.5};  // b missing: written null
  q.verified = false;
  parametric::VerifiedValue v;
  v.value = Value("margin_fine", 0.4, true);
  v.front = 0.6;
  v.bounded = true;
  v.bound = 0.5;
  v.met = false;
  q.verification = {v};
  p.front.points = {q};
  p.front.evaluations = 25;
  p.front.replayed = 3;
  parametric::ParetoReferencePoint ref;
  ref.reference.label = "thesis";
  ref.reference.values = {1.0, 2.0};
  ref.values = {Value("mass_kg", 11.0, true)};
  ref.objective = 11.0;
  ref.second = kInf;
  ref.verified = true;
  p.front.references = {ref};
  const nlohmann::json all = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(all), (Set{"baseline", "pareto"}));
  EXPECT_EQ(all["baseline"]["mass_kg"]["value"], 10.0);
  const nlohmann::json& j = all["pareto"];
  EXPECT_EQ(Keys(j), (Set{"objective", "second", "second_sense", "levels", "evaluations",
                          "replayed", "verify", "references"}));
  EXPECT_EQ(j["objective"], "mass_kg");
  EXPECT_EQ(j["second"], "margin");
  EXPECT_EQ(j["second_sense"], "maximize");
  EXPECT_EQ(j["evaluations"], 25);
  EXPECT_EQ(j["replayed"], 3);
  EXPECT_EQ(j["verify"],
            (nlohmann::json{{"evaluators", {"margin_fine"}}, {"unverified_levels", 1}}));
  ASSERT_EQ(j["levels"].size(), 1u);
  const nlohmann::json& l = j["levels"][0];
  EXPECT_EQ(Keys(l), (Set{"level", "objective", "second", "feasible", "dominated", "status",
                          "evaluations", "replayed", "variables", "verified", "verification"}));
  EXPECT_EQ(l["level"], 0.5);
  EXPECT_EQ(l["objective"], 9.0);
  EXPECT_EQ(l["second"], 0.6);
  EXPECT_EQ(l["feasible"], true);
  EXPECT_EQ(l["dominated"], false);
  EXPECT_EQ(l["status"], "converged");
  EXPECT_EQ(l["evaluations"], 20);
  EXPECT_EQ(l["replayed"], 3);
  EXPECT_EQ(l["variables"]["a"], 1.5);
  EXPECT_TRUE(l["variables"]["b"].is_null());
  EXPECT_EQ(l["verified"], false);
  EXPECT_EQ(l["verification"]["margin_fine"]["bound"], 0.5);
  EXPECT_EQ(l["verification"]["margin_fine"]["met"], false);
  ASSERT_EQ(j["references"].size(), 1u);
  const nlohmann::json& e = j["references"][0];
  EXPECT_EQ(Keys(e), (Set{"label", "variables", "objective", "second", "values", "verified",
                          "verification"}));
  EXPECT_EQ(e["label"], "thesis");
  EXPECT_EQ(e["variables"], (nlohmann::json{{"a", 1.0}, {"b", 2.0}}));
  EXPECT_EQ(e["objective"], 11.0);
  EXPECT_TRUE(e["second"].is_null());  // inf
  EXPECT_EQ(e["values"]["mass_kg"]["value"], 11.0);
  EXPECT_EQ(e["verified"], true);

  p.verify_evaluators.reset();
  p.front.references.clear();
  p.second_maximized = false;
  const nlohmann::json k = ToJson(r)["pareto"];
  EXPECT_EQ(Keys(k),
            (Set{"objective", "second", "second_sense", "levels", "evaluations", "replayed"}));
  EXPECT_EQ(k["second_sense"], "minimize");
  EXPECT_EQ(Keys(k["levels"][0]).count("verification"), 0u);
}

TEST(DesignOptimizationResults, SensitivityAtAGivenDesign) {
  R r;
  r.sensitivity_design = std::vector<std::pair<std::string, double>>{{"kp", 12000.0}};
  R::Sensitivity& s = r.sensitivity.emplace();
  s.at = "the given design ([sensitivity.at])";
  s.evaluators = {"mass_kg", "margin"};
  s.relative_step = 0.01;
  s.absolute_step = 1e-3;
  s.result.nominal = {Value("mass_kg", 10.0, true)};
  s.result.evaluations = 5;
  parametric::ParameterSensitivity q;
  q.parameter.name = "density";
  q.parameter.unit = "kg/m3";
  q.parameter.nominal = 1600;
  q.parameter.relative = true;
  q.step = 16;
  parametric::SensitivityValue a;
  a.evaluator = "mass_kg";
  a.nominal = 10;
  a.minus = 9.9;
  a.plus = 10.1;
  a.derivative = 0.00625;
  a.derivative_half = 0.00625;
  a.step_agreement = 0;
  a.elasticity = 1.0;
  parametric::SensitivityValue b;  // every number NaN
  b.evaluator = "margin";
  b.constrained = true;
  b.met_nominal = true;
  b.met_minus = false;
  b.met_plus = true;
  q.values = {a, b};
  s.result.parameters = {q};
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Set{"sensitivity_design", "sensitivity"}));
  EXPECT_EQ(j["sensitivity_design"], (nlohmann::json{{"kp", 12000.0}}));
  const nlohmann::json& t = j["sensitivity"];
  EXPECT_EQ(Keys(t), (Set{"at", "evaluators", "nominal", "parameters", "relative_step",
                          "absolute_step", "designs_evaluated"}));
  EXPECT_EQ(t["at"], "the given design ([sensitivity.at])");
  EXPECT_EQ(t["evaluators"], (nlohmann::json{"mass_kg", "margin"}));
  EXPECT_EQ(t["nominal"]["mass_kg"]["value"], 10.0);
  EXPECT_EQ(t["relative_step"], 0.01);
  EXPECT_EQ(t["absolute_step"], 1e-3);
  EXPECT_EQ(t["designs_evaluated"], 5);
  ASSERT_EQ(t["parameters"].size(), 1u);
  const nlohmann::json& p = t["parameters"][0];
  EXPECT_EQ(Keys(p), (Set{"name", "unit", "nominal", "step", "relative", "values"}));
  EXPECT_EQ(p["name"], "density");
  EXPECT_EQ(p["unit"], "kg/m3");
  EXPECT_EQ(p["nominal"], 1600.0);
  EXPECT_EQ(p["step"], 16.0);
  EXPECT_EQ(p["relative"], true);
  EXPECT_EQ(p["values"]["mass_kg"], (nlohmann::json{{"nominal", 10.0},
                                                    {"minus", 9.9},
                                                    {"plus", 10.1},
                                                    {"derivative", 0.00625},
                                                    {"derivative_half_step", 0.00625},
                                                    {"step_agreement", 0.0},
                                                    {"elasticity", 1.0}}));
  const nlohmann::json& m = p["values"]["margin"];
  EXPECT_EQ(Keys(m), (Set{"nominal", "minus", "plus", "derivative", "derivative_half_step",
                          "step_agreement", "elasticity", "met"}));
  for (const char* k : {"nominal", "minus", "plus", "derivative", "derivative_half_step",
                        "step_agreement", "elasticity"}) {
    EXPECT_TRUE(m[k].is_null()) << k;
  }
  EXPECT_EQ(m["met"], (nlohmann::json{{"nominal", true}, {"minus", false}, {"plus", true}}));
}

}  // namespace
}  // namespace design::study
