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

double ValueOfForTest(const std::vector<NamedValue>& values, const std::string& name) {
  for (const NamedValue& v : values) {
    if (v.name == name) return v.value.ok ? v.value.value : std::nan("");
  }
  return std::nan("");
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

// The verification of every point and the reference designs, on the same tube front with the
// torsional buckling safety factor as a constraint of the problem. A verification under a
// design torque k times the problem's must give the factor / k at every point (the factor is
// the governing buckling torque over the design torque), and it must be met exactly where
// factor / k still clears the problem's bound; the ε constraint's evaluator, verified under the
// same settings, must equal the front's value and meet its level. The reference (the 0.1143 m
// tube) must carry the tube-formula mass.
TEST(ParetoFront, EveryPointIsVerifiedAndAViolationUnderTheVerificationSettingsIsFound) {
  DesignProblem p = MassOnly();
  p.constraints = {{"torsional_buckling_safety_factor", optimize::Bound::kGreaterEqual, 1.0, 1.0}};
  // The factors on the front without verification, to put the verification torque between them.
  const ParetoFront plain =
      SolveParetoFront(p, BuiltinEvaluators(), FrequencyLevels(), TightOptions(1, 1));
  ASSERT_TRUE(plain.complete);
  std::vector<double> factors;
  for (const ParetoPoint& q : plain.points) {
    ASSERT_TRUE(q.feasible);
    factors.push_back(ValueOfForTest(q.solution.at_best, "torsional_buckling_safety_factor"));
    EXPECT_TRUE(q.verification.empty());
    EXPECT_FALSE(q.verified);
  }
  ASSERT_LT(factors.front(), factors.back());  // a stiffer (wider) tube buckles later
  // k between the first and the last point's factor (bound 1): the first fails, the last holds.
  const double k = std::sqrt(factors.front() * factors.back());
  ParetoOptions po = FrequencyLevels();
  ParetoVerification v;
  v.evaluators = {"torsional_buckling_safety_factor", "first_bending_frequency_Hz"};
  v.settings = p.settings;
  v.settings.design_torque_N_m = k * p.settings.design_torque_N_m;
  po.verify = v;
  po.references = {{"Table 4.1 tube", {0.1143}}};
  std::vector<double> first_run;  // every verification value of the 1-thread run
  for (int threads : {1, 2}) {
    const ParetoFront f = SolveParetoFront(p, BuiltinEvaluators(), po, TightOptions(threads, 1));
    std::vector<double> values;
    for (const ParetoPoint& q : f.points) {
      for (const VerifiedValue& w : q.verification) values.push_back(w.value.value.value);
    }
    if (threads == 1) first_run = values;
    EXPECT_EQ(values, first_run);  // any thread count: the same verification
    ASSERT_TRUE(f.complete);
    ASSERT_EQ(f.points.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      const ParetoPoint& q = f.points[i];
      ASSERT_EQ(q.verification.size(), 2u);
      const VerifiedValue& b = q.verification[0];
      EXPECT_TRUE(b.bounded);
      EXPECT_EQ(b.bound, 1.0);
      EXPECT_EQ(b.front, factors[i]);
      EXPECT_NEAR(b.value.value.value * k / factors[i], 1.0, 1e-12) << i;
      EXPECT_EQ(b.met, factors[i] / k >= 1.0) << i;
      const VerifiedValue& w = q.verification[1];
      EXPECT_TRUE(w.bounded);
      EXPECT_EQ(w.bound, q.level);  // the ε constraint of this level
      EXPECT_EQ(w.value.value.value, q.second);
      EXPECT_TRUE(w.met);
      EXPECT_EQ(q.verified, b.met && w.met);
    }
    EXPECT_FALSE(f.points.front().verified);
    EXPECT_TRUE(f.points.back().verified);
    ASSERT_EQ(f.references.size(), 1u);
    const ParetoReferencePoint& r = f.references[0];
    const double ro = 0.1143 / 2, ri = ro - kTubeWall;
    EXPECT_NEAR(r.objective / (2800 * kPi * (ro * ro - ri * ri) * kLength), 1.0, 1e-12);
    EXPECT_GT(r.second, 0.0);
    EXPECT_EQ(r.verification.size(), 2u);
  }
  // Bad verification and reference input.
  ParetoOptions bad = po;
  bad.verify->evaluators = {"no_such_evaluator"};
  EXPECT_THROW(SolveParetoFront(p, BuiltinEvaluators(), bad, TightOptions(1, 1)), InputError);
  bad = po;
  bad.verify->evaluators.clear();
  EXPECT_THROW(SolveParetoFront(p, BuiltinEvaluators(), bad, TightOptions(1, 1)), InputError);
  bad = po;
  bad.references = {{"two values", {0.1, 0.1}}};
  EXPECT_THROW(SolveParetoFront(p, BuiltinEvaluators(), bad, TightOptions(1, 1)), InputError);
  bad = po;
  bad.references = {{"outside the bounds", {0.5}}};
  EXPECT_THROW(SolveParetoFront(p, BuiltinEvaluators(), bad, TightOptions(1, 1)), InputError);
}

}  // namespace
}  // namespace design::parametric
