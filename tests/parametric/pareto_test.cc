// The ε-constraint Pareto driver (design/parametric/pareto.h) on a front known in closed form:
// the mass of the pinned-pinned aluminium tube against its first bending frequency over the
// outer diameter (wall fixed). Mass grows with the diameter and so does the frequency, so the
// least mass with f1 >= ε is the diameter whose frequency is ε (test_designs.h); every level's
// optimum must sit there, the front must be monotone and undominated, identical for 1 and 2
// threads, and a rerun with --resume must replay every evaluation. Dominance marking and bad
// input are checked on constructed cases.

#include "design/parametric/pareto.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "design/core/error.h"
#include "test_designs.h"

namespace design::parametric {
namespace {

using namespace test_designs;
namespace fs = std::filesystem;

DesignProblem MassOnly() {
  DesignProblem p = MinimumMassTube();
  p.constraints.clear();
  return p;
}

ParetoOptions FrequencyLevels() {
  ParetoOptions po;
  po.second = {"first_bending_frequency_Hz", optimize::Sense::kMaximize, 1.0};
  po.levels = {30.0, 40.0, 50.0};
  return po;
}

TEST(ParetoFront, MassAgainstFrequencyOfATubeIsTheClosedFormCurve) {
  const ParetoFront f =
      SolveParetoFront(MassOnly(), BuiltinEvaluators(), FrequencyLevels(), TightOptions(1, 2));
  ASSERT_TRUE(f.complete);
  ASSERT_EQ(f.points.size(), 3u);
  double previous_mass = 0.0;
  for (const ParetoPoint& p : f.points) {
    ASSERT_TRUE(p.feasible) << p.solution.result.message;
    const double od = MinimumMassTubeDiameter(p.level);
    std::cout << "[ achieved ] f >= " << p.level << " Hz: od " << p.solution.best_values[0]
              << " vs closed form " << od << ", mass " << p.objective << " kg\n";
    EXPECT_NEAR(p.solution.best_values[0] / od, 1.0, 2e-4);  // FE frequency error ~1e-5
    EXPECT_NEAR(p.second, p.level, 1e-3 * p.level);          // the ε constraint is active
    EXPECT_GT(p.objective, previous_mass);                   // a stricter level costs mass
    EXPECT_FALSE(p.dominated);
    previous_mass = p.objective;
  }
  // Any thread count: the same front.
  const ParetoFront g =
      SolveParetoFront(MassOnly(), BuiltinEvaluators(), FrequencyLevels(), TightOptions(2, 2));
  ASSERT_EQ(g.points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(g.points[i].solution.best_values, f.points[i].solution.best_values) << i;
    EXPECT_EQ(g.points[i].objective, f.points[i].objective) << i;
  }
}

TEST(ParetoFront, AResumedFrontReplaysEveryLevelsHistory) {
  const fs::path dir = fs::temp_directory_path() / "design_pareto_resume";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ParetoOptions po = FrequencyLevels();
  po.history_path = [&](std::size_t i) {
    return (dir / ("level" + std::to_string(i) + ".jsonl")).string();
  };
  std::vector<std::size_t> seen;
  po.on_level = [&](std::size_t i, const DesignSolution&) { seen.push_back(i); };
  optimize::OptimizeOptions o = TightOptions(1, 1);
  o.history.resume = false;
  const ParetoFront first = SolveParetoFront(MassOnly(), BuiltinEvaluators(), po, o);
  ASSERT_TRUE(first.complete);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_GT(first.evaluations, 0u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(fs::exists(po.history_path(i)));
  o.history.resume = true;
  const ParetoFront again = SolveParetoFront(MassOnly(), BuiltinEvaluators(), po, o);
  EXPECT_EQ(again.evaluations, 0u);
  EXPECT_EQ(again.replayed, first.evaluations);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again.points[i].solution.best_values, first.points[i].solution.best_values);
  }
  fs::remove_all(dir);
}

TEST(ParetoFront, DominatedPointsAreMarkedNotDropped) {
  auto point = [](double f1, double f2, bool feasible = true) {
    ParetoPoint p;
    p.objective = f1;
    p.second = f2;
    p.feasible = feasible;
    return p;
  };
  // Minimise f1, maximise f2: (2, 5) is dominated by (1, 6); (1, 6) and (3, 8) are not; the
  // infeasible (0, 9) would dominate everything but does not count.
  std::vector<ParetoPoint> pts = {point(1, 6), point(2, 5), point(3, 8), point(0, 9, false)};
  MarkDominated(&pts, optimize::Sense::kMinimize, optimize::Sense::kMaximize);
  EXPECT_FALSE(pts[0].dominated);
  EXPECT_TRUE(pts[1].dominated);
  EXPECT_FALSE(pts[2].dominated);
  EXPECT_FALSE(pts[3].dominated);
  // Equal points do not dominate each other.
  std::vector<ParetoPoint> twins = {point(1, 1), point(1, 1)};
  MarkDominated(&twins, optimize::Sense::kMinimize, optimize::Sense::kMinimize);
  EXPECT_FALSE(twins[0].dominated || twins[1].dominated);
}

TEST(ParetoFront, BadInputIsRefused) {
  ParetoOptions po = FrequencyLevels();
  po.second.evaluator = "no_such_evaluator";
  EXPECT_THROW(SolveParetoFront(MassOnly(), BuiltinEvaluators(), po, TightOptions(1, 1)),
               InputError);
  po = FrequencyLevels();
  po.levels.clear();
  EXPECT_THROW(SolveParetoFront(MassOnly(), BuiltinEvaluators(), po, TightOptions(1, 1)),
               InputError);
  po.levels = {30.0, std::nan("")};
  EXPECT_THROW(SolveParetoFront(MassOnly(), BuiltinEvaluators(), po, TightOptions(1, 1)),
               InputError);
  po = FrequencyLevels();
  po.second.scale = 0.0;
  EXPECT_THROW(SolveParetoFront(MassOnly(), BuiltinEvaluators(), po, TightOptions(1, 1)),
               InputError);
}

}  // namespace
}  // namespace design::parametric
