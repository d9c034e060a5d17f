// Controller parameters per AMB (a chain variable whose target names an AMB):
//  - ApplyDesign gives that AMB its own chain and leaves the others on the shared one; the
//    feedback carries it on both of the AMB's axes (against MakeAxisController of the chain);
//  - invariant: per-AMB gains all equal to the shared value give the shared design's values,
//    bit for bit, for the structural, FE closed-loop, reduced-model and Floquet evaluators;
//  - a driver problem with a known optimum: the largest levitation margin over two AMBs' k_p
//    with different upper bounds is the smaller bound's k_i k_p / k_x;
//  - refusals: an unknown AMB, the same quantity freed twice, shared and per-AMB together.

#include <gtest/gtest.h>

#include "design/control/amb.h"
#include "design/core/error.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/robust_design_problem.h"
#include "design/robust/robust_stability.h"
#include "test_designs.h"

namespace design::parametric {
namespace {

using test_designs::AluminiumTube;
using test_designs::Amb;
using test_designs::CoarseBox;
using test_designs::ConfigurationOne;

Design TwoAmbTube() {
  Design d = AluminiumTube();
  robust::AmbSite a = Amb(1.0), b = Amb(2.0);
  a.name = "AMB1";
  b.name = "AMB2";
  d.driveline.ambs = {a, b};
  return d;
}

DesignVariable Kp(const std::string& target, double lower, double upper) {
  return {"kp_" + target, VariableKind::kProportionalGain, target, {}, lower, upper};
}

void ExpectSameBlock(const control::SisoBlock& a, const control::SisoBlock& b) {
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.B, b.B);
  EXPECT_EQ(a.C, b.C);
  EXPECT_EQ(a.D, b.D);
  EXPECT_EQ(a.E, b.E);
}

TEST(PerAmbController, ADesignVariableGivesOneAmbItsOwnChain) {
  const Design base = ConfigurationOne();
  const std::vector<DesignVariable> vars = {Kp("AMB2", 1000, 40000)};
  CheckVariables(base, vars);
  EXPECT_EQ(BaselineValue(base, vars[0]), base.driveline.controller.pid.kp_A_m);
  const Design d = ApplyDesign(base, vars, {9000.0});
  const std::vector<control::AxisControllerOptions> chains = AmbControllers(d.driveline);
  ASSERT_EQ(chains.size(), 3u);
  EXPECT_EQ(chains[0].pid.kp_A_m, base.driveline.controller.pid.kp_A_m);
  EXPECT_EQ(chains[1].pid.kp_A_m, 9000.0);
  EXPECT_EQ(chains[2].pid.kp_A_m, base.driveline.controller.pid.kp_A_m);
  EXPECT_EQ(BaselineValue(d, vars[0]), 9000.0);

  const robust::NcvAmbDriveline model(NcvSpecAt(d.driveline));
  const control::AmbFeedback fb = DrivelineFeedback(d.driveline, model.ambs());
  ASSERT_EQ(fb.axes.size(), 6u);
  for (std::size_t axis = 0; axis < 6; ++axis) {
    const control::AxisController expected = control::MakeAxisController(chains[axis / 2]);
    ExpectSameBlock(fb.axes[axis].controller, expected.controller);
    ExpectSameBlock(fb.axes[axis].amplifier, expected.amplifier);
  }
  // The reduced model's levitation ratio follows the smallest per-AMB gain.
  const EvaluatorRegistry r = BuiltinEvaluators();
  const EvaluatorSettings s = CoarseBox();
  const double shared = r.Get("ncv_levitation_ratio").evaluate(base, s).value;
  const double own = r.Get("ncv_levitation_ratio").evaluate(d, s).value;
  EXPECT_NEAR(own / shared, 9000.0 / base.driveline.controller.pid.kp_A_m, 1e-14);
}

TEST(PerAmbController, EqualPerAmbGainsGiveTheSharedDesignsValues) {
  const EvaluatorRegistry r = BuiltinEvaluators();
  // The tube with two AMBs: structural and FE closed-loop evaluators.
  const Design tube = TwoAmbTube();
  const double kp = tube.driveline.controller.pid.kp_A_m;
  const Design tube_own = ApplyDesign(tube, {Kp("AMB1", 1e3, 1e5), Kp("AMB2", 1e3, 1e5)}, {kp, kp});
  ASSERT_EQ(tube_own.driveline.amb_controllers.size(), 2u);
  EvaluatorSettings s;
  s.damping_max_frequency_Hz = 5000;  // the tube's lateral modes sit above the default 200 Hz
  for (const char* name : {"levitation_margin", "first_bending_frequency_Hz",
                           "closed_loop_spectral_abscissa_per_s", "min_lateral_damping_ratio"}) {
    const EvaluatorValue a = r.Get(name).evaluate(tube, s);
    const EvaluatorValue b = r.Get(name).evaluate(tube_own, s);
    ASSERT_TRUE(a.ok && b.ok) << name << ": " << a.message << " / " << b.message;
    EXPECT_EQ(a.value, b.value) << name;
  }
  // Configuration I: the reduced model and the Floquet points.
  const Design c1 = ConfigurationOne();
  const double kp1 = c1.driveline.controller.pid.kp_A_m;
  const Design c1_own = ApplyDesign(
      c1, {Kp("AMB1", 1e3, 1e5), Kp("AMB2", 1e3, 1e5), Kp("AMB3", 1e3, 1e5)}, {kp1, kp1, kp1});
  EvaluatorSettings box = CoarseBox();
  box.robust.refine_speeds = false;
  for (const char* name : {"ncv_levitation_ratio", "ncv_min_bending_damping_ratio"}) {
    EXPECT_EQ(r.Get(name).evaluate(c1, box).value, r.Get(name).evaluate(c1_own, box).value) << name;
  }
  const std::vector<GridPoint> points = {{box.robust.box.speeds_rad_s[2], 3, 0}};
  const GridEvaluator& g = r.Get("worst_floquet_exponent_per_s").grid;
  EXPECT_EQ(g.at_points(c1, box, points, nullptr), g.at_points(c1_own, box, points, nullptr));
}

TEST(PerAmbController, OneAmbsGainFreeRaisesTheMarginToItsBound) {
  // The shared chain at 30000 A/m, AMB1's own k_p free in [2000, 20000] from 5000: the margin
  // min_j k_i k_p,j / k_x is AMB1's, rising with its k_p, so the optimum is AMB1 at its bound
  // with margin k_i · 20000 / k_x (the two AMBs are alike); AMB2 keeps the shared 30000.
  DesignProblem p;
  p.baseline = TwoAmbTube();
  p.baseline.driveline.controller.pid.kp_A_m = 30000;
  p.variables = {Kp("AMB1", 2000, 20000)};
  p.variables[0].initial = 5000;
  p.objective = {"levitation_margin", optimize::Sense::kMaximize, 1.0};
  optimize::OptimizeOptions o;
  o.driver.nlopt.algorithm = optimize::NloptAlgorithm::kCobyla;
  o.driver.max_evaluations = 300;
  o.driver.x_tolerance = 1e-10;
  const DesignSolution s = SolveDesignProblem(p, BuiltinEvaluators(), o);
  const control::AmbLinearization g = control::LinearizeAmb(p.baseline.driveline.ambs[0].amb);
  const double expected = g.current_gain_N_A * 20000 / g.position_stiffness_N_m;
  ASSERT_FALSE(s.at_best.empty());
  EXPECT_NEAR(s.at_best[0].value.value, expected, 1e-6 * expected);
  EXPECT_NE(s.at_best[0].value.message.find("AMB1"), std::string::npos)
      << s.at_best[0].value.message;
  EXPECT_NEAR(s.best_values[0], 20000.0, 1e-2);
  EXPECT_EQ(AmbControllers(s.best.driveline)[1].pid.kp_A_m, 30000.0);
}

TEST(PerAmbController, BadTargetsAndDoubleFreedGainsAreRefused) {
  const Design d = TwoAmbTube();
  const auto message = [&](const std::vector<DesignVariable>& vars) -> std::string {
    try {
      CheckVariables(d, vars);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({Kp("AMB9", 1e3, 1e5)}).find("not an AMB"), std::string::npos);
  DesignVariable twice = Kp("AMB1", 1e3, 1e5);
  twice.name = "again";
  EXPECT_NE(message({Kp("AMB1", 1e3, 1e5), twice}).find("same quantity"), std::string::npos);
  DesignVariable shared = Kp("", 1e3, 1e5);
  EXPECT_NE(message({shared, Kp("AMB2", 1e3, 1e5)}).find("cannot both be free"), std::string::npos);
  EXPECT_EQ(message({Kp("AMB1", 1e3, 1e5), Kp("AMB2", 1e3, 1e5)}), "");
}

}  // namespace
}  // namespace design::parametric
