// Drivers on design problems whose optimum is known in closed form, one per new variable kind
// (tube diameter, ply angle, AMB position, PID gain, ply count), and thread-count invariance.

#include "design/parametric/design_problem.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/control/amb.h"
#include "test_designs.h"

namespace design::parametric {
namespace {

using namespace test_designs;

// Minimum-mass tube with f1 >= f*: the constraint is active at the closed-form diameter
// (test_designs.h).
TEST(DesignProblem, TubeDiameterForMinimumMassAtAFrequencyBound) {
  const DesignSolution s =
      SolveDesignProblem(MinimumMassTube(), BuiltinEvaluators(), TightOptions());
  ASSERT_TRUE(s.result.feasible) << s.result.message;
  const double od = MinimumMassTubeDiameter();
  std::cout << "[ achieved ] od " << s.best_values[0] << " vs closed form " << od << "\n";
  EXPECT_NEAR(s.best_values[0] / od, 1.0, 2e-4);  // 16-element FE frequency error ~1e-5
  EXPECT_TRUE(s.result.constraints[0].active);
}

// The longest pinned-pinned tube with f1 >= f* (maximum mass, which is proportional to the
// length): f1 = (pi / L)^2 sqrt(E I / (rho A)) / (2 pi), so L* = pi (sqrt(E I / (rho A)) /
// (2 pi f*))^(1/2). The support at the far end moves with the end.
TEST(DesignProblem, SegmentLengthForTheLongestTubeAtAFrequencyBound) {
  DesignProblem p;
  p.baseline = AluminiumTube();
  const double f_target = 40.0;
  p.variables = {{"L", VariableKind::kSegmentLength, "tube", {}, 1.0, 6.0}};
  p.objective = {"shaft_mass_kg", optimize::Sense::kMaximize, 1.0};
  p.constraints = {{"first_bending_frequency_Hz", optimize::Bound::kGreaterEqual, f_target, 1.0}};
  const DesignSolution s = SolveDesignProblem(p, BuiltinEvaluators(), TightOptions());
  ASSERT_TRUE(s.result.feasible) << s.result.message;
  const double ro = 0.1143 / 2, ri = ro - 1.651e-3;
  const double c = std::sqrt(75e9 / 2800 * (ro * ro + ri * ri) / 4);  // sqrt(E I / (rho A))
  const double length = kPi * std::sqrt(c / (2 * kPi * f_target));
  std::cout << "[ achieved ] L " << s.best_values[0] << " vs closed form " << length << "\n";
  EXPECT_NEAR(s.best_values[0] / length, 1.0, 2e-4);
  // The far support moved with the end.
  const model::ConstraintSpec& far = s.best.driveline.structure.constraints[1];
  EXPECT_NEAR(far.at.x_m, s.best_values[0], 1e-12);
}

// G* of [theta, -theta, -90, 90] is largest at 45 degrees (Q-bar66 peaks there), and so is the
// first torsion frequency.
TEST(DesignProblem, PlyAngleForMaximumTorsionFrequency) {
  DesignProblem p;
  p.baseline = FmcTube(30 * kDeg, 0.772e-3);
  p.variables = {{"theta", VariableKind::kPlyAngle, "FMC", {0, 1}, 10 * kDeg, 80 * kDeg}};
  p.objective = {"first_torsion_frequency_Hz", optimize::Sense::kMaximize, 100.0};
  const DesignSolution s = SolveDesignProblem(p, BuiltinEvaluators(), TightOptions());
  std::cout << "[ achieved ] theta " << s.best_values[0] / kDeg << " deg\n";
  EXPECT_NEAR(s.best_values[0] / kDeg, 45.0, 0.05);
}

// One stiff AMB on a pinned-pinned tube: the first bending frequency is largest with the
// support at mid-span (symmetry; the first mode's antinode).
TEST(DesignProblem, AmbPositionForMaximumFirstFrequency) {
  DesignProblem p;
  p.baseline = AluminiumTube(20);
  robust::AmbSite a = Amb(0.9);
  a.amb.rotor_mass_kg = 0;
  a.amb.sensor_offset_m = 0;
  p.baseline.driveline.ambs.push_back(a);
  p.variables = {{"x", VariableKind::kAmbPosition, "AMB", {}, 0.5, kLength - 0.5}};
  p.objective = {"first_bending_frequency_Hz", optimize::Sense::kMaximize, 10.0};
  const DesignSolution s = SolveDesignProblem(p, BuiltinEvaluators(), TightOptions());
  std::cout << "[ achieved ] x " << s.best_values[0] << " m vs L/2 = " << kLength / 2 << "\n";
  // The optimum is a kink (mode 1 and 2 cross there): derivative-free COBYLA lands on it to
  // its x tolerance; the node is where the design puts it.
  EXPECT_NEAR(s.best_values[0], kLength / 2, 5e-3);
}

// The smallest k_p with k_i k_p / k_x >= 1.5 minimises the (stiffness-driven) first frequency.
TEST(DesignProblem, ProportionalGainAtTheLevitationMarginBound) {
  DesignProblem p;
  p.baseline = AluminiumTube(12);
  const robust::AmbSite a = Amb(1.5);
  p.baseline.driveline.ambs.push_back(a);
  p.variables = {
      {"kp", VariableKind::kProportionalGain, "", {}, 5e3, 1e5, optimize::Scaling::kLog}};
  p.objective = {"first_bending_frequency_Hz", optimize::Sense::kMinimize, 10.0};
  p.constraints = {{"levitation_margin", optimize::Bound::kGreaterEqual, 1.5, 1.0}};
  const DesignSolution s = SolveDesignProblem(p, BuiltinEvaluators(), TightOptions());
  const control::AmbLinearization g = control::LinearizeAmb(a.amb);
  const double kp = 1.5 * g.position_stiffness_N_m / g.current_gain_N_A;
  std::cout << "[ achieved ] kp " << s.best_values[0] << " vs " << kp << "\n";
  EXPECT_NEAR(s.best_values[0] / kp, 1.0, 1e-5);
}

// Ply counts are enumerated: the lightest count whose buckling factor meets the bound.
TEST(DesignProblem, PlyCountIsTheLightestFeasibleOne) {
  DesignProblem p;
  p.baseline = FmcTube(45 * kDeg, 0.3e-3);
  p.variables = {{"n", VariableKind::kPlyCount, "FMC", {0, 1, 2, 3}, 1, 6},
                 {"od", VariableKind::kOuterDiameter, "tube", {}, 0.1, 0.12}};
  p.objective = {"shaft_mass_kg", optimize::Sense::kMinimize, 1.0};
  const double bound = 2.0;
  p.constraints = {
      {"torsional_buckling_safety_factor", optimize::Bound::kGreaterEqual, bound, 1.0}};
  const DesignSolution s = SolveDesignProblem(p, BuiltinEvaluators(), TightOptions());
  ASSERT_TRUE(s.result.feasible) << s.result.message;
  // Independent: enumerate the counts at the smallest diameter directly.
  const EvaluatorRegistry r = BuiltinEvaluators();
  int lightest = 0;
  for (int n = 1; n <= 6 && lightest == 0; ++n) {
    const Design d = ApplyDesign(p.baseline, p.variables, {static_cast<double>(n), 0.1});
    if (r.Get("torsional_buckling_safety_factor").evaluate(d, p.settings).value >= bound)
      lightest = n;
  }
  ASSERT_GT(lightest, 1) << "the test needs a bound the thinnest wall misses";
  EXPECT_EQ(static_cast<int>(s.best_values[0]), lightest);
}

TEST(DesignProblem, ResultsAreIdenticalForAnyThreadCount) {
  DesignProblem p;
  p.baseline = AluminiumTube();
  p.variables = {{"od", VariableKind::kOuterDiameter, "tube", {}, 0.05, 0.2},
                 {"wall", VariableKind::kWallThickness, "tube", {}, 1e-3, 4e-3}};
  p.objective = {"shaft_mass_kg", optimize::Sense::kMinimize, 1.0};
  p.constraints = {{"first_bending_frequency_Hz", optimize::Bound::kGreaterEqual, 40.0, 1.0},
                   {"torsional_buckling_safety_factor", optimize::Bound::kGreaterEqual, 3.0, 1.0}};
  const DesignSolution one = SolveDesignProblem(p, BuiltinEvaluators(), TightOptions(1, 3));
  const DesignSolution two = SolveDesignProblem(p, BuiltinEvaluators(), TightOptions(2, 3));
  ASSERT_EQ(one.best_values.size(), 2u);
  EXPECT_EQ(one.best_values, two.best_values);
  EXPECT_EQ(one.result.best_objective, two.result.best_objective);
  ASSERT_EQ(one.result.starts.size(), two.result.starts.size());
  for (std::size_t k = 0; k < one.result.starts.size(); ++k) {
    EXPECT_EQ(one.result.starts[k].best_objective, two.result.starts[k].best_objective);
  }
}

TEST(DesignProblem, UnknownEvaluatorsAndBadScalesAreRefused) {
  DesignProblem p;
  p.baseline = AluminiumTube();
  p.variables = {{"od", VariableKind::kOuterDiameter, "tube", {}, 0.05, 0.2}};
  p.objective = {"shaft_mas_kg", optimize::Sense::kMinimize, 1.0};
  try {
    p.Check(BuiltinEvaluators());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("known: shaft_mass_kg"), std::string::npos) << e.what();
  }
  p.objective.evaluator = "shaft_mass_kg";
  p.constraints = {{"levitation_margin", optimize::Bound::kGreaterEqual, 1.0, 0.0}};
  EXPECT_THROW(p.Check(BuiltinEvaluators()), InputError);
}

}  // namespace
}  // namespace design::parametric
