// The critical-set driver over a design problem (robust_design_problem.h) and the grid form of
// worst_floquet_exponent_per_s:
//  - the grid form agrees with the evaluator: its full grid's worst equals the evaluator's
//    value (a second scheme: verdicts first, the worst points at full accuracy), and its value
//    at every grid point recomputed one point at a time equals the grid's; a second temperature
//    of a temperature-independent driveline repeats the first's values (invariant);
//  - the per-thread workspace keeps a structure's models and drops them when it changes;
//  - the adapter on a min-max problem with a closed-form answer: min over kp of
//    max_p (kp/1000 − p)² over p ∈ {−1, …, 3} is 4 at kp = 1000, reached in the rounds the
//    outer approximation predicts; stored verifications are reused on a resume;
//  - Configuration I's gains over a coarse box: the best design's verified worst equals the
//    evaluator at that design, and the loop's agreement holds;
//  - refusals: an objective without a grid form, a maximised one, a ply count.

#include "design/parametric/robust_design_problem.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <map>

#include "design/core/error.h"
#include "test_designs.h"

namespace design::parametric {
namespace {

using test_designs::CoarseBox;
using test_designs::ConfigurationOne;

TEST(FloquetGridForm, AgreesWithTheEvaluatorPointByPoint) {
  const Design d = ConfigurationOne();
  EvaluatorSettings s = CoarseBox();
  s.temperature_deviations_K = {-40.0, 0.0};  // the sections do not depend on temperature
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const EvaluatorInfo& e = registry.Get("worst_floquet_exponent_per_s");
  ASSERT_TRUE(e.grid.available());
  const GridVerification v = e.grid.over_grid(d, s, parallel::Parallelism{2});
  ASSERT_TRUE(v.complete);
  ASSERT_EQ(v.points.size(), v.values.size());
  ASSERT_EQ(v.points.size() % 2, 0u);
  const std::size_t half = v.points.size() / 2;
  ASSERT_GT(half, s.robust.box.size());  // speeds refined at the design's combination speeds
  const EvaluatorValue value = e.evaluate(d, s);
  ASSERT_TRUE(value.ok) << value.message;
  EXPECT_NEAR(v.worst, value.value, 1e-6 * std::abs(value.value));

  // `points` lists the grid over_grid evaluates, without evaluating it.
  ASSERT_TRUE(e.grid.points);
  EXPECT_TRUE(e.grid.points(d, s) == v.points);

  GridWorkspace ws;
  const std::vector<double> at = e.grid.at_points(d, s, v.points, &ws);
  ASSERT_EQ(at.size(), v.points.size());
  std::size_t bitwise = 0;
  for (std::size_t i = 0; i < at.size(); ++i) bitwise += at[i] == v.values[i] ? 1 : 0;
  EXPECT_EQ(bitwise, at.size()) << "at_points differs from over_grid in the last bits";
  double worst_error = 0.0, worst_repeat = 0.0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    worst_error = std::max(worst_error, std::abs(at[i] - v.values[i]));
    if (i < half) {
      EXPECT_EQ(v.points[i].model_index, 0u);
      EXPECT_EQ(v.points[i + half].model_index, 1u);
      worst_repeat = std::max(worst_repeat, std::abs(v.values[i] - v.values[i + half]));
    }
  }
  EXPECT_LT(worst_error, 1e-12);
  EXPECT_LT(worst_repeat, 1e-12);
}

TEST(FloquetGridForm, TheWorkspaceKeepsAStructuresModelsAndDropsThemWhenItChanges) {
  Design d = ConfigurationOne();
  EvaluatorSettings s = CoarseBox();
  s.robust.refine_speeds = false;
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const EvaluatorInfo& e = registry.Get("worst_floquet_exponent_per_s");
  const std::vector<GridPoint> points = {{s.robust.box.speeds_rad_s[1], 3, 0},
                                         {s.robust.box.speeds_rad_s[2], 1, 0}};
  GridWorkspace ws;
  ws.structure = {1.0};
  const std::vector<double> first = e.grid.at_points(d, s, points, &ws);
  EXPECT_TRUE(ws.Holds());
  const GridCache* cache = ws.cache.get();
  d.driveline.controller.pid.kd_A_s_m *= 1.5;  // a controller change keeps the models
  const std::vector<double> kept = e.grid.at_points(d, s, points, &ws);
  EXPECT_EQ(ws.cache.get(), cache);
  const std::vector<double> fresh = e.grid.at_points(d, s, points, nullptr);
  ASSERT_EQ(kept.size(), fresh.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(kept[i], fresh[i]);
    EXPECT_NE(kept[i], first[i]);  // the gain matters
  }
  ws.structure = {2.0};
  EXPECT_FALSE(ws.Holds());
  (void)e.grid.at_points(d, s, points, &ws);
  EXPECT_TRUE(ws.Holds());
}

// g(x, p) = (k_p / 1000 − p)² on the grid p ∈ {−1, 0, 1, 2, 3} (GridPoint::speed_rad_s carries
// p): min over k_p of the max is 4, at k_p = 1000.
EvaluatorRegistry ClosedFormRegistry(std::atomic<int>* grids) {
  const auto g = [](const Design& d, double p) {
    const double x = d.driveline.controller.pid.kp_A_m / 1000;
    return (x - p) * (x - p);
  };
  EvaluatorRegistry r;
  EvaluatorInfo e;
  e.name = "closed_form_worst";
  e.evaluate = [g](const Design& d, const EvaluatorSettings&) {
    double worst = 0;
    for (int p = -1; p <= 3; ++p) worst = std::max(worst, g(d, p));
    return EvaluatorValue{worst, true, ""};
  };
  e.grid.at_points = [g](const Design& d, const EvaluatorSettings&,
                         const std::vector<GridPoint>& points, GridWorkspace*) {
    std::vector<double> out;
    for (const GridPoint& p : points) out.push_back(g(d, p.speed_rad_s));
    return out;
  };
  e.grid.over_grid = [g, grids](const Design& d, const EvaluatorSettings&,
                                const parallel::Parallelism&) {
    ++*grids;
    GridVerification v;
    v.complete = true;
    v.worst = 0;
    for (int p = -1; p <= 3; ++p) {
      v.points.push_back({static_cast<double>(p), static_cast<std::size_t>(p + 1), 0});
      v.values.push_back(g(d, p));
      v.worst = std::max(v.worst, v.values.back());
    }
    return v;
  };
  r.Add(e);
  r.Add(BuiltinEvaluators().Get("levitation_margin"));
  return r;
}

DesignProblem ClosedFormProblem() {
  DesignProblem p;
  p.baseline = ConfigurationOne();
  p.baseline.driveline.controller.pid.kp_A_m = 4000;
  p.variables = {{"kp", VariableKind::kProportionalGain, "", {}, 100.0, 5000.0}};
  p.objective = {"closed_form_worst", optimize::Sense::kMinimize, 1.0};
  return p;
}

RobustSolveOptions ClosedFormOptions() {
  RobustSolveOptions o;
  o.robust.active_set.initial_points = 1;
  o.robust.active_set.points_added = 1;
  o.robust.active_set.agreement_tolerance = 1e-6;
  o.robust.active_set.max_rounds = 5;
  o.robust.optimize = [](int) {
    optimize::OptimizeOptions oo;
    oo.driver.nlopt.algorithm = optimize::NloptAlgorithm::kCobyla;
    oo.driver.max_evaluations = 400;
    oo.driver.x_tolerance = 1e-10;
    oo.driver.f_tolerance = 1e-12;
    return oo;
  };
  return o;
}

TEST(DesignGridProblem, SolvesAMinMaxProblemWithAKnownAnswerInThePredictedRounds) {
  std::atomic<int> grids{0};
  const EvaluatorRegistry registry = ClosedFormRegistry(&grids);
  const DesignProblem p = ClosedFormProblem();
  RobustSolveOptions o = ClosedFormOptions();
  std::map<std::string, GridVerification> store;
  o.save_verification = [&](const std::string& tag, const GridVerification& v) { store[tag] = v; };
  const RobustDesignSolution s = SolveRobustDesignProblem(p, registry, o);
  // Start x = 4: worst p = −1 → C = {−1}; round 1 goes to the lower bound x = 0.1, whose worst
  // is p = 3 → C = {−1, 3}; round 2 finds x = 1, max 4, which the grid confirms.
  ASSERT_EQ(s.robust.status, RobustDesignResult::Status::kAgreed) << s.robust.message;
  ASSERT_EQ(s.robust.rounds.size(), 2u);
  EXPECT_EQ(s.robust.verifications, 3);
  EXPECT_EQ(grids.load(), 3);
  EXPECT_EQ(store.size(), 3u);
  EXPECT_NEAR(s.robust.rounds[0].x[0], 100.0, 1e-3);
  EXPECT_NEAR(s.best_values.at(0), 1000.0, 1e-2);
  EXPECT_NEAR(s.robust.best()->verification.worst, 4.0, 1e-7);
  EXPECT_DOUBLE_EQ(s.best.driveline.controller.pid.kp_A_m, s.best_values[0]);
  ASSERT_EQ(s.at_best.size(), 1u);
  EXPECT_NEAR(s.at_best[0].value.value, 4.0, 1e-7);
  ASSERT_EQ(s.at_baseline.size(), 1u);
  EXPECT_NEAR(s.at_baseline[0].value.value, 25.0, 1e-12);  // (4 + 1)², from the start's grid

  // A resume: every verification comes from the store, none is computed again.
  o.load_verification = [&](const std::string& tag, GridVerification* v) {
    const auto it = store.find(tag);
    if (it == store.end()) return false;
    *v = it->second;
    return true;
  };
  const RobustDesignSolution again = SolveRobustDesignProblem(p, registry, o);
  EXPECT_EQ(grids.load(), 3);
  EXPECT_EQ(again.best_values, s.best_values);
}

TEST(DesignGridProblem, RefusesWhatTheDriverCannotSolve) {
  std::atomic<int> grids{0};
  const EvaluatorRegistry registry = ClosedFormRegistry(&grids);
  DesignProblem p = ClosedFormProblem();
  const RobustSolveOptions o = ClosedFormOptions();
  p.objective.evaluator = "levitation_margin";
  EXPECT_THROW(SolveRobustDesignProblem(p, registry, o), InputError);
  p = ClosedFormProblem();
  p.objective.sense = optimize::Sense::kMaximize;
  EXPECT_THROW(SolveRobustDesignProblem(p, registry, o), InputError);
  EXPECT_EQ(grids.load(), 0);
}

TEST(DesignGridProblem, ConfigurationOneGainsOverACoarseBox) {
  DesignProblem p;
  p.baseline = ConfigurationOne();
  p.settings = CoarseBox();
  p.variables = {
      {"kp", VariableKind::kProportionalGain, "", {}, 5000.0, 40000.0, optimize::Scaling::kLog},
      {"kd", VariableKind::kDerivativeGain, "", {}, 2.0, 300.0, optimize::Scaling::kLog}};
  p.objective = {"worst_floquet_exponent_per_s", optimize::Sense::kMinimize, 0.01};
  p.constraints = {{"levitation_margin", optimize::Bound::kGreaterEqual, 1.2, 0.1}};
  RobustSolveOptions o;
  o.robust.active_set.initial_points = 4;
  o.robust.active_set.points_added = 4;
  o.robust.active_set.agreement_tolerance = 1e-4;
  o.robust.active_set.max_rounds = 3;
  o.verification_parallelism = parallel::Parallelism{2};
  o.robust.optimize = [](int) {
    optimize::OptimizeOptions oo;
    oo.driver.nlopt.algorithm = optimize::NloptAlgorithm::kCobyla;
    oo.driver.max_evaluations = 30;
    oo.driver.nan_policy = optimize::NanPolicy::kPenalty;
    oo.parallelism = parallel::Parallelism{2};
    return oo;
  };
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const RobustDesignSolution s = SolveRobustDesignProblem(p, registry, o);
  ASSERT_NE(s.robust.best(), nullptr) << s.robust.message;
  const GridVerification& v = s.robust.best()->verification;
  ASSERT_TRUE(v.complete);
  ::testing::Test::RecordProperty(
      "summary", s.robust.message + "; kp " + std::to_string(s.best_values[0]) + ", kd " +
                     std::to_string(s.best_values[1]) + ", worst " + std::to_string(v.worst) +
                     ", start " + std::to_string(s.robust.start.worst));
  // The verified worst of the best design is the evaluator's value there (the other scheme).
  const EvaluatorValue direct = registry.Get(p.objective.evaluator).evaluate(s.best, p.settings);
  ASSERT_TRUE(direct.ok) << direct.message;
  EXPECT_NEAR(v.worst, direct.value, 1e-6 * std::abs(direct.value));
  if (s.robust.status == RobustDesignResult::Status::kAgreed) {
    EXPECT_LE(s.robust.last()->verification.worst,
              s.robust.last()->set_worst + o.robust.active_set.agreement_tolerance);
  }
  // The optimum is robustly stable over the box and no worse than the start (Table 4.5).
  EXPECT_LT(v.worst, 0.0);
  EXPECT_LE(v.worst, s.robust.start.worst + 1e-9);
  ASSERT_EQ(s.at_best.size(), 2u);
  EXPECT_GE(s.at_best[1].value.value, 1.2 - 1e-3);
}

}  // namespace
}  // namespace design::parametric
