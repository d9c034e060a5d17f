// The Floquet evaluators of a parametric design (robust_stability_index,
// worst_floquet_exponent_per_s) on Configuration I:
//  - against the robust library called directly on study::ConfigurationOneSpec() (the reduced
//    model, the design's refined box and a brute-force evaluation of every point at full
//    accuracy, not the evaluator's verdicts-first scheme);
//  - invariants: S integrates over the temperature axis with weights summing to 1 (a driveline
//    whose sections do not depend on temperature gives the single-temperature values), and
//    below the levitation limit (kp k_i < k_x, an indefinite static stiffness) no operating
//    point is stable, so S = 0 and the margin is positive;
//  - refusals: a driveline without U-joints, a box with its own temperature axis, a segment
//    length variable on a driveline whose joint influence coefficients it would leave stale.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "design/control/closed_loop.h"
#include "design/control/closed_loop_modes.h"
#include "design/core/error.h"
#include "design/core/units.h"
#include "design/parametric/config1_pid.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/driveline.h"
#include "design/parametric/evaluators.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_box.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"
#include "test_designs.h"

namespace design::parametric {
namespace {

using test_designs::CoarseBox;
using test_designs::ConfigurationOne;
using test_designs::NineModes;

TEST(FloquetEvaluators, EqualTheRobustLibraryOnTheBuiltInConfigurationOne) {
  const Design d = ConfigurationOne();
  const EvaluatorSettings s = CoarseBox();
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const EvaluatorValue index = registry.Get("robust_stability_index").evaluate(d, s);
  const EvaluatorValue worst = registry.Get("worst_floquet_exponent_per_s").evaluate(d, s);
  ASSERT_TRUE(index.ok) << index.message;
  ASSERT_TRUE(worst.ok) << worst.message;

  const robust::NcvAmbDriveline model(NineModes());
  const control::AmbFeedback fb =
      control::UniformFeedback(model.ambs(), control::AxisControllerOptions{});
  const robust::OperatingBoxKinematics kin = robust::DesignBoxKinematics(
      model, fb, robust::ComputeBoxKinematics(model, s.robust.box), s.robust.box.speeds_rad_s);
  ASSERT_GT(kin.box.speeds_rad_s.size(), s.robust.box.speeds_rad_s.size());  // refined
  const robust::RobustStabilityResult ref =
      robust::EvaluateRobustStabilityParallel(model, kin, fb, s.robust.floquet, {2});
  ASSERT_TRUE(ref.complete);
  EXPECT_DOUBLE_EQ(index.value, ref.index) << index.message;
  EXPECT_NEAR(worst.value, ref.worst_exponent_per_s, 1e-6 * std::abs(ref.worst_exponent_per_s))
      << worst.message;
  EXPECT_NE(worst.message.find("rpm"), std::string::npos) << worst.message;
  EXPECT_GE(index.value, 0.0);
  EXPECT_LE(index.value, 1.0);
}

// Tracked critical points (RobustStabilitySettings::track_critical_points): a point refined for
// design a, evaluated for design b (other gains), moves to design b's own nearest refined speed
// that is not a base speed; the reference is the robust library called directly there. Base
// speeds and the points of design b's own grid do not move, so a verification is unchanged.
TEST(FloquetEvaluators, TrackedCriticalPointsMoveToTheDesignsOwnCombinationSpeeds) {
  EvaluatorSettings s;
  for (int k = 0; k <= 5; ++k)
    s.robust.box.speeds_rad_s.push_back(1000.0 * k * units::kRpmToRadPerS);
  s.robust.box.torques_N_m = {2500.0};
  s.robust.box.misalignments_rad = {8.0 * units::kPi / 180};
  s.robust.refine_speeds = true;
  s.robust.floquet.multiplier_tolerance = 1e-6;
  EvaluatorSettings tracked = s;
  tracked.robust.track_critical_points = true;
  const std::vector<double>& base = s.robust.box.speeds_rad_s;
  auto is_base = [&](double w) { return std::find(base.begin(), base.end(), w) != base.end(); };

  const Design a = ConfigurationOne();
  Design b = a;
  b.driveline.controller.pid.kp_A_m = 13000;
  b.driveline.controller.pid.kd_A_s_m = 150;
  const robust::NcvAmbDriveline model(NineModes());
  const control::AmbFeedback fa = control::UniformFeedback(model.ambs(), a.driveline.controller);
  const control::AmbFeedback fb = control::UniformFeedback(model.ambs(), b.driveline.controller);
  // A refined (not base) speed of design a near 4000 RPM, and design b's nearest one.
  double from = 0.0, to = -1.0;
  const double target = 4000 * units::kRpmToRadPerS;
  for (double w : robust::RefineSpeedsAtCombinations(model, fa, base)) {
    if (!is_base(w) && std::abs(w - target) < std::abs(from - target)) from = w;
  }
  ASSERT_GT(from, 0.0);
  for (double w : robust::RefineSpeedsAtCombinations(model, fb, base)) {
    if (!is_base(w) && (to < 0 || std::abs(w - from) < std::abs(to - from))) to = w;
  }
  ASSERT_LE(std::abs(to - from), 0.05 * from) << "no speed of design b within 5 %";
  ASSERT_NE(to, from);  // the zone moved with the gains
  std::cout << "[ achieved ] point at " << from << " rad/s moved to " << to << " rad/s\n";

  const robust::OperatingBoxKinematics kin = robust::ComputeBoxKinematics(model, s.robust.box);
  auto direct = [&](double speed) {
    robust::OperatingBox one = kin.box;
    one.speeds_rad_s = {speed};
    robust::StabilityWorkspace ws;
    return robust::EvaluatePointStability(model.Plant(one.Point(0), kin.cases[0]), fb,
                                          s.robust.floquet, &ws)
        .max_real_exponent_per_s;
  };
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const GridEvaluator& g = registry.Get("worst_floquet_exponent_per_s").grid;
  const std::vector<double> moved =
      g.at_points(b, tracked, {{from, 0, 0}, {base[4], 0, 0}}, nullptr);
  const std::vector<double> fixed = g.at_points(b, s, {{from, 0, 0}}, nullptr);
  ASSERT_EQ(moved.size(), 2u);
  EXPECT_EQ(moved[0], direct(to));
  EXPECT_EQ(fixed[0], direct(from));
  EXPECT_NE(moved[0], fixed[0]);
  EXPECT_EQ(moved[1], direct(base[4]));  // a base speed stays

  // Design b's own grid: the same values with and without tracking (a verification's points).
  const std::vector<GridPoint> own = g.points(b, s);
  EXPECT_EQ(g.at_points(b, tracked, own, nullptr), g.at_points(b, s, own, nullptr));
}

TEST(FloquetEvaluators, TheIndexIntegratesOverTemperatureWithWeightsSummingToOne) {
  const Design d = ConfigurationOne();
  EvaluatorSettings one = CoarseBox();
  one.robust.refine_speeds = false;  // the invariant does not need it; cheaper
  one.robust.box.speeds_rad_s = {2500 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  EvaluatorSettings three = one;
  three.temperature_deviations_K = {-40.0, 0.0, 55.0};
  const EvaluatorRegistry registry = BuiltinEvaluators();
  for (const char* name : {"robust_stability_index", "worst_floquet_exponent_per_s"}) {
    const EvaluatorValue a = registry.Get(name).evaluate(d, one);
    const EvaluatorValue b = registry.Get(name).evaluate(d, three);
    ASSERT_TRUE(a.ok && b.ok) << a.message << " / " << b.message;
    EXPECT_NEAR(a.value, b.value, 1e-12 * std::max(1.0, std::abs(a.value))) << name;
  }
}

TEST(FloquetEvaluators, BelowTheLevitationLimitNoOperatingPointIsStable) {
  Design d = ConfigurationOne();
  d.driveline.controller.pid.kp_A_m = 1000;  // Configuration I levitates above ~4.6e3 A/m
  EvaluatorSettings s = CoarseBox();
  s.robust.refine_speeds = false;
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const EvaluatorValue margin = registry.Get("levitation_margin").evaluate(d, s);
  ASSERT_TRUE(margin.ok);
  ASSERT_LT(margin.value, 1.0);
  const EvaluatorValue index = registry.Get("robust_stability_index").evaluate(d, s);
  const EvaluatorValue worst = registry.Get("worst_floquet_exponent_per_s").evaluate(d, s);
  ASSERT_TRUE(index.ok && worst.ok);
  EXPECT_EQ(index.value, 0.0) << index.message;
  EXPECT_GT(worst.value, 0.0);
  EXPECT_NE(index.message.find("12 of 12"), std::string::npos) << index.message;
}

// Relative parameter perturbations as grid axes (EvaluatorSettings::perturbations): the models
// are every temperature × value combination with the product of trapezoid weights (worked out
// by hand), and the evaluators over a gap axis equal the same evaluators on designs whose AMB
// gaps were edited by hand: S the weighted sum of theirs, the worst exponent and the levitation
// ratio the worst of theirs. 20 modes (the 9-mode basis is too coarse for the levitation limit
// to follow the gap: 515 A/m at 0.9 g against 1843 at g) and kp = 4800 A/m, just above the
// 20-mode limit (4587 A/m), so a 10 % smaller gap (k_x ∝ 1/g³ grows faster than k_i ∝ 1/g²;
// limit 5144 A/m) drops below it.
TEST(FloquetEvaluators, ParameterPerturbationsAreModelsOfTheGridWeightedLikeItsAxes) {
  EvaluatorSettings s = CoarseBox();
  s.robust.refine_speeds = false;
  s.temperature_deviations_K = {0.0, 10.0, 30.0};
  s.perturbations = {{"amb_gap", {-0.1, 0.0, 0.1}}};
  std::string why;
  ASSERT_TRUE(s.IsValid(&why)) << why;
  ASSERT_EQ(s.NumModels(), 9u);
  const double wt[] = {1.0 / 6, 1.0 / 2, 1.0 / 3}, wg[] = {0.25, 0.5, 0.25};
  double sum = 0.0;
  for (std::size_t m = 0; m < 9; ++m) {
    EXPECT_NEAR(s.ModelWeight(m), wt[m % 3] * wg[m / 3], 1e-15) << m;
    EXPECT_EQ(s.ModelTemperature(m), s.temperature_deviations_K[m % 3]);
    EXPECT_EQ(s.ModelPerturbations(m), std::vector<double>{s.perturbations[0].relative[m / 3]});
    sum += s.ModelWeight(m);
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_EQ(s.ModelLabel(7), "dT = 10 K, amb_gap +10 %");

  // The evaluators, on a driveline whose sections do not depend on temperature: one temperature.
  s.temperature_deviations_K = {0.0};
  Design d = ConfigurationOne();
  d.driveline.ncv->chain.num_modes = 20;
  d.driveline.controller.pid.kp_A_m = 4800;
  const EvaluatorRegistry registry = BuiltinEvaluators();
  EvaluatorSettings plain = s;
  plain.perturbations.clear();
  double index = 0.0, worst = -1e300, ratio = 1e300;
  std::vector<double> each;
  for (std::size_t k = 0; k < 3; ++k) {
    Design edited = d;
    edited.driveline.ncv->chain.complete_repeated_groups = true;  // as every perturbed model
    for (robust::AmbSite& site : edited.driveline.ambs) {
      site.amb.gap_m *= 1.0 + s.perturbations[0].relative[k];
    }
    const EvaluatorValue i = registry.Get("robust_stability_index").evaluate(edited, plain);
    const EvaluatorValue w = registry.Get("worst_floquet_exponent_per_s").evaluate(edited, plain);
    const EvaluatorValue l = registry.Get("ncv_levitation_ratio").evaluate(edited, plain);
    ASSERT_TRUE(i.ok && w.ok && l.ok) << i.message << w.message << l.message;
    index += wg[k] * i.value;
    worst = std::max(worst, w.value);
    ratio = std::min(ratio, l.value);
    each.push_back(i.value);
  }
  ASSERT_NE(each[0], each[2]) << "the gap must matter here";
  const EvaluatorValue i = registry.Get("robust_stability_index").evaluate(d, s);
  const EvaluatorValue w = registry.Get("worst_floquet_exponent_per_s").evaluate(d, s);
  const EvaluatorValue l = registry.Get("ncv_levitation_ratio").evaluate(d, s);
  ASSERT_TRUE(i.ok && w.ok && l.ok) << i.message << w.message << l.message;
  std::cout << "[ achieved ] S over the gap axis " << i.value << " (models " << each[0] << ", "
            << each[1] << ", " << each[2] << "), worst " << w.value << " 1/s, levitation ratio "
            << l.value << "\n";
  EXPECT_NEAR(i.value, index, 1e-12);
  EXPECT_EQ(w.value, worst);
  EXPECT_EQ(l.value, ratio);
  EXPECT_NE(l.message.find("amb_gap -10 %"), std::string::npos) << l.message;
  // The grid's points carry the model index: 12 per model.
  const std::vector<GridPoint> points =
      registry.Get("worst_floquet_exponent_per_s").grid.points(d, s);
  ASSERT_EQ(points.size(), 36u);
  EXPECT_EQ(points[35].model_index, 2u);

  // Refused: a value at -100 %, values out of order, a parameter twice.
  EvaluatorSettings bad = s;
  bad.perturbations = {{"amb_gap", {-1.0, 0.0}}};
  EXPECT_FALSE(bad.IsValid(&why));
  bad.perturbations = {{"amb_gap", {0.1, 0.0}}};
  EXPECT_FALSE(bad.IsValid(&why));
  bad.perturbations = {{"load_inertia", {0.0}}, {"load_inertia", {0.1}}};
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("twice"), std::string::npos) << why;
}

TEST(FloquetEvaluators, ADrivelineWithoutJointsOrABoxIsRefused) {
  Design d = ConfigurationOne();
  const EvaluatorRegistry registry = BuiltinEvaluators();
  EvaluatorSettings no_box;
  EXPECT_THROW(registry.Get("robust_stability_index").evaluate(d, no_box), InputError);
  d.driveline.ncv.reset();
  const std::vector<NamedValue> v =
      EvaluateAll(d, {"worst_floquet_exponent_per_s"}, registry, CoarseBox());
  ASSERT_EQ(v.size(), 1u);
  EXPECT_FALSE(v[0].value.ok);
  EXPECT_NE(v[0].value.message.find("U-joint"), std::string::npos) << v[0].value.message;

  EvaluatorSettings own_temperature = CoarseBox();
  own_temperature.robust.box.temperature_deviations_K = {-10.0, 10.0};
  std::string why;
  EXPECT_FALSE(own_temperature.IsValid(&why));
  EXPECT_NE(why.find("temperature"), std::string::npos) << why;
}

// The AVC evaluators against robust::EvaluateAvcOverBox on the built-in 9-mode model.
TEST(FloquetEvaluators, AvcEvaluatorsEqualTheRobustLibrary) {
  Design d = ConfigurationOne();
  d.avc = {1.0, 1e-9};
  EvaluatorSettings s = CoarseBox();
  s.robust.box.speeds_rad_s = {3000 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  s.avc.harmonic.num_harmonics = 2;
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const std::vector<NamedValue> v =
      EvaluateAll(d,
                  {"avc_robust_convergence", "avc_worst_rms_vibration_m", "avc_worst_rms_current_A",
                   "avc_worst_peak_current_A", "avc_worst_peak_force_ratio",
                   "avc_worst_peak_coil_voltage_V", "avc_worst_peak_slew_rate_A_per_s",
                   "avc_worst_peak_coil_power_W", "avc_worst_amplifier_limit_ratio"},
                  registry, s);
  for (const NamedValue& x : v) ASSERT_TRUE(x.value.ok) << x.name << ": " << x.value.message;

  const robust::NcvAmbDriveline model(NineModes());
  robust::AvcBoxOptions o = s.avc;
  o.weights = {d.avc};
  const robust::AvcBoxResult ref = robust::EvaluateAvcOverBox(
      model, robust::ComputeBoxKinematics(model, s.robust.box),
      control::UniformFeedback(model.ambs(), control::AxisControllerOptions{}),
      robust::ReferenceExcitation(model.fe_model(), s.imbalance), o, {2});
  EXPECT_DOUBLE_EQ(v[0].value.value, ref.sigma[0]);
  EXPECT_DOUBLE_EQ(v[1].value.value, ref.worst_rms_vibration_m[0]);
  EXPECT_DOUBLE_EQ(v[2].value.value, ref.worst_rms_current_A[0]);
  EXPECT_DOUBLE_EQ(v[3].value.value, ref.worst_peak_current_A[0]);
  EXPECT_DOUBLE_EQ(v[4].value.value, ref.worst_peak_force_ratio[0]);
  EXPECT_GT(v[4].value.value, 0.0);
  EXPECT_DOUBLE_EQ(v[5].value.value, ref.worst_peak_coil_voltage_V[0]);
  EXPECT_DOUBLE_EQ(v[6].value.value, ref.worst_peak_slew_rate_A_s[0]);
  EXPECT_DOUBLE_EQ(v[7].value.value, ref.worst_peak_coil_power_W[0]);
  // Every AMB has the same limits, so the worst ratio is the largest worst level over its limit
  // (max over points and axes commutes with the max of the three).
  const control::AmbCoilOptions limits = model.ambs()[0].amb.coil;
  EXPECT_DOUBLE_EQ(v[8].value.value, std::max({v[5].value.value / limits.supply_voltage_V,
                                               v[6].value.value / limits.slew_rate_limit_A_s,
                                               v[7].value.value / limits.control_power_limit_W}));
  // The coil voltage is at least the bias drop R i_bias plus L times the peak slew rate minus
  // R times the peak current and the peak motional voltage M (|R i + L di/dt + c dx/dt| >=
  // L |di/dt| - R |i| - |c dx/dt| at the instant of the peak slew rate), and at most the bias
  // drop plus all three.
  const control::AmbOptions& amb = model.ambs()[0].amb;
  const double R = amb.coil.resistance_ohm, L = control::CoilInductance(amb);
  const double motional = ref.worst_peak_motional_voltage_V[0];
  EXPECT_GT(motional, 0.0);
  EXPECT_GE(v[5].value.value,
            R * amb.bias_current_A + L * v[6].value.value - R * v[3].value.value - motional);
  EXPECT_LE(v[5].value.value,
            R * amb.bias_current_A + L * v[6].value.value + R * v[3].value.value + motional);
  std::cout << "[ achieved ] worst coil voltage " << v[5].value.value << " V, of which motional "
            << "at most " << motional << " V\n";

  // Each point's stability check follows the problem's Floquet options (as the Floquet
  // evaluators' own): an analysis held to 8 steps cannot reach a 1e-14 tolerance, so no point is
  // certified stable and the box has no steady state.
  EvaluatorSettings unconverged = s;
  unconverged.robust.floquet.multiplier_tolerance = 1e-14;
  unconverged.robust.floquet.max_steps = 8;
  const NamedValue none =
      EvaluateAll(d, {"avc_worst_rms_vibration_m"}, registry, unconverged).at(0);
  EXPECT_FALSE(none.value.ok);
  EXPECT_NE(none.value.message.find("no steady state"), std::string::npos) << none.value.message;

  Design weak = d;
  weak.driveline.controller.pid.kp_A_m = 1000;
  const std::vector<NamedValue> u = EvaluateAll(weak, {"avc_robust_convergence"}, registry, s);
  EXPECT_FALSE(u[0].value.ok);
  EXPECT_NE(u[0].value.message.find("no steady state"), std::string::npos) << u[0].value.message;
}

// The AVC evaluators' speeds refined at the design's forced resonances (avc_refine_speeds):
// every inserted speed is one where a harmonic kΩ of the running speed meets a closed-loop
// natural frequency (the eigenvalues solved again there), and the refined box's worst peak current
// is a dense uniform speed grid's (61 speeds: the reference), which the two base speeds miss.
TEST(FloquetEvaluators, AvcSpeedsRefinedAtForcedResonancesCatchTheResonancePeak) {
  Design d = ConfigurationOne();
  d.avc = {1.0, 1e-9};
  EvaluatorSettings s = CoarseBox();
  // The 98 Hz bending pair (damping ratio 0.045) meets 2Ω near 2950 RPM.
  const std::vector<double> base = {1500 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  s.robust.box.speeds_rad_s = base;
  s.avc.harmonic.num_harmonics = 2;

  const robust::NcvAmbDriveline model(NineModes());
  const control::AmbFeedback fb =
      control::UniformFeedback(model.ambs(), control::AxisControllerOptions{});
  const robust::SpeedRefinementOptions& ro = s.robust.refinement;
  const std::vector<double> refined = robust::RefineSpeedsAtResonances(model, fb, base, 2, ro);
  ASSERT_GT(refined.size(), base.size());
  for (double w : refined) {
    if (w == base.front() || w == base.back()) continue;
    double closest = std::numeric_limits<double>::infinity();
    const control::ClosedLoop loop = control::AssembleClosedLoop(model.NominalPlant(w), fb);
    for (const control::ClosedLoopMode& m : control::ClosedLoopModes(loop)) {
      if (!(m.frequency_hz > 0) || m.damping_ratio > ro.max_damping_ratio) continue;
      for (int k = 1; k <= 2; ++k) {
        closest = std::min(closest, std::abs(2 * units::kPi * m.frequency_hz / (k * w) - 1));
      }
    }
    // Within the inserted offset plus the linear interpolation of ω(Ω) between the base speeds.
    EXPECT_LT(closest, ro.relative_offset + 0.01) << w / units::kRpmToRadPerS << " rpm";
  }

  const EvaluatorRegistry registry = BuiltinEvaluators();
  const auto peak = [&](const EvaluatorSettings& x) {
    const NamedValue v = EvaluateAll(d, {"avc_worst_peak_current_A"}, registry, x).at(0);
    EXPECT_TRUE(v.value.ok) << v.value.message;
    return v.value.value;
  };
  const double plain = peak(s);
  EvaluatorSettings r = s;
  r.avc_refine_speeds = true;
  const double at_resonances = peak(r);
  EvaluatorSettings dense = s;
  dense.robust.box.speeds_rad_s.clear();
  for (int i = 0; i <= 60; ++i) {
    dense.robust.box.speeds_rad_s.push_back(base.front() + (base.back() - base.front()) * i / 60);
  }
  const double reference = peak(dense);
  std::cout << "peak current: base speeds " << plain << " A, refined " << at_resonances
            << " A, 61 speeds " << reference << " A\n";
  EXPECT_GE(at_resonances, plain);  // a superset of the points
  EXPECT_NEAR(at_resonances, reference, 0.05 * reference);
  EXPECT_LT(plain, 0.8 * reference);  // the base speeds alone step over the resonance

  // The time-domain form finds a point's model by its index, which a per-model refinement
  // would shift: with several models the combination is refused, with the reason.
  EvaluatorSettings both = r;
  both.avc_time_domain.enabled = true;
  both.temperature_deviations_K = {-10.0, 10.0};
  const NamedValue refused = EvaluateAll(d, {"avc_worst_peak_current_A"}, registry, both).at(0);
  EXPECT_FALSE(refused.value.ok);
  EXPECT_NE(refused.value.message.find("refine_speeds"), std::string::npos)
      << refused.value.message;
}

// The placement design of config1_avc_pid_placement.toml (issue 21) on the built-in
// Configuration I (20 modes).
Design PlacementDesign() {
  Design base;
  base.driveline =
      DrivelineFromNcvSpec(study::ConfigurationOneSpec(), study::ConfigurationOneController());
  base.avc = {1.0, 830e-12};  // w_eff 830 um^2/A^2
  return ApplyDesign(base,
                     {{"kp", VariableKind::kProportionalGain, "", {}, 1000, 3e6},
                      {"kd", VariableKind::kDerivativeGain, "", {}, 1, 1000},
                      {"x1", VariableKind::kAmbPosition, "AMB1", {}, 0.3, 3.0},
                      {"x2", VariableKind::kAmbPosition, "AMB2", {}, 3.45, 5.0},
                      {"x3", VariableKind::kAmbPosition, "AMB3", {}, 4.6, 6.5}},
                     {6457, 1.06, 1.509, 3.788, 5.218});
}

// Its box: 121 uniform speeds over 3000-4815 RPM x {0, 2500} N m x {0, 4} deg.
EvaluatorSettings PlacementBox() {
  EvaluatorSettings s;
  for (int i = 0; i < 121; ++i) {
    s.robust.box.speeds_rad_s.push_back((3000.0 + 1815.0 * i / 120) * units::kRpmToRadPerS);
  }
  s.robust.box.torques_N_m = {0, 2500};
  s.robust.box.misalignments_rad = {0, 4 * units::kPi / 180};
  s.robust.floquet.multiplier_tolerance = 1e-6;  // the study's [floquet]
  s.avc.harmonic.num_harmonics = 4;
  return s;
}

// Issue 21: the placement design of config1_avc_pid_placement.toml (20 modes, AMBs at 1.509 /
// 3.788 / 5.218 m, kp 6457 A/m, kd 1.06 A s/m) on 121 uniform speeds over 3000-4815 RPM x {0,
// 2500} N m x {0, 4} deg. The AVC evaluators' stability check found 4 points unstable (4421.75
// and 4542.75 RPM at 4 deg, both torques) where the Floquet evaluator called every point stable
// (-0.0262 1/s): its speed refinement had thinned the 121 base speeds to 49 and dropped both.
// Reference: the adaptive Dormand-Prince monodromy (another integrator than the evaluator's
// ETDRK4) at those four points, every one of which is a speed of the box, so the worst exponent
// over the box must be at least their largest and S below 1.
TEST(FloquetEvaluators, TheRefinedBoxKeepsTheBaseSpeedsInsideInstabilityZones) {
  const Design d = PlacementDesign();
  const EvaluatorSettings s = PlacementBox();

  const robust::NcvAmbDriveline model(NcvSpecAt(d.driveline, 0.0));
  const control::AmbFeedback fb = DrivelineFeedback(d.driveline, model.ambs());
  robust::OperatingBox zone = s.robust.box;
  zone.speeds_rad_s = {s.robust.box.speeds_rad_s[94], s.robust.box.speeds_rad_s[102]};
  zone.misalignments_rad = {s.robust.box.misalignments_rad[1]};
  const robust::OperatingBoxKinematics kin = robust::ComputeBoxKinematics(model, zone);
  floquet::FloquetOptions reference;
  reference.method = floquet::Method::kDormandPrince54;
  robust::StabilityWorkspace ws;
  double worst_reference = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < zone.size(); ++i) {
    const robust::PointStability p = robust::EvaluatePointStability(
        model.Plant(zone.Point(i), kin.cases[zone.CaseOf(i)]), fb, reference, &ws);
    EXPECT_EQ(p.verdict, floquet::Verdict::kUnstable)
        << zone.Point(i).speed_rad_s / units::kRpmToRadPerS << " rpm";
    worst_reference = std::max(worst_reference, p.max_real_exponent_per_s);
  }
  EXPECT_GT(worst_reference, 0.5);  // 0.897 1/s at 4421.75 RPM, 2500 N m

  const EvaluatorRegistry registry = BuiltinEvaluators();
  const EvaluatorValue worst = registry.Get("worst_floquet_exponent_per_s").evaluate(d, s);
  const EvaluatorValue index = registry.Get("robust_stability_index").evaluate(d, s);
  ASSERT_TRUE(worst.ok && index.ok) << worst.message << "; " << index.message;
  std::cout << "worst " << worst.value << " 1/s (" << worst.message << "), S " << index.value
            << " (" << index.message << "); Dormand-Prince " << worst_reference << " 1/s\n";
  EXPECT_GE(worst.value, worst_reference - 1e-6 * worst_reference);
  EXPECT_LT(index.value, 1.0);
}

// The AVC evaluators name the first point without a steady state and which loop failed there:
// on the 4 points {4406.625, 4421.75} RPM x {0, 4} deg at no torque, the one at 4421.75 RPM and
// 4 deg, whose own loop is unstable (Dormand-Prince above: +0.83 1/s).
TEST(FloquetEvaluators, TheAvcEvaluatorsNameTheUnsteadyPointAndItsLoop) {
  const Design d = PlacementDesign();
  EvaluatorSettings s = PlacementBox();
  s.robust.box.speeds_rad_s = {4406.625 * units::kRpmToRadPerS, 4421.75 * units::kRpmToRadPerS};
  s.robust.box.torques_N_m = {0};
  const EvaluatorValue v = BuiltinEvaluators().Get("avc_robust_convergence").evaluate(d, s);
  ASSERT_FALSE(v.ok);
  std::cout << v.message << "\n";
  for (const char* part : {"1 of 4 operating points have no steady state", "first at 4421.75 rpm",
                           "0 N m, 4 deg", "the actual loop", "max Re lambda = 0.83"}) {
    EXPECT_NE(v.message.find(part), std::string::npos) << part << " not in: " << v.message;
  }
}

TEST(FloquetEvaluators, ASegmentLengthIsNotAVariableOfADrivelineWithJoints) {
  const Design d = ConfigurationOne();
  DesignVariable v{
      "L1", VariableKind::kSegmentLength, d.driveline.structure.segments[0].name, {}, 3.0, 3.6};
  try {
    CheckVariables(d, {v});
    ADD_FAILURE() << "a segment length with U-joints must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("influence coefficients"), std::string::npos) << e.what();
  }
}

// The reduced model's nominal criteria (ncv_levitation_ratio, ncv_min_bending_damping_ratio,
// ncv_peak_sensitivity, the imbalance current and force ratios, the frequency separation) against
// the Configuration I PID study's own evaluation of the same design (config1_pid::PidStudyModel on
// study::ConfigurationOneSpec(), a second code path): equal, and the thread-workspace form equals
// the plain one.
TEST(NcvNominalEvaluators, EqualThePidStudysCriteria) {
  const Design d = ConfigurationOne();
  EvaluatorSettings s = CoarseBox();
  s.sensitivity_speeds_rad_s = {0.0, 5000 * units::kRpmToRadPerS};
  config1_pid::Criteria c;
  c.sensitivity_speeds_rad_s = s.sensitivity_speeds_rad_s;
  c.imbalance = true;  // on the static-corrected twin, swept over the box's speeds
  c.placement = true;  // default band and orders on both sides
  const config1_pid::PidStudyModel model(NineModes(), s.robust.box,
                                         control::AxisControllerOptions{}, c, s.robust.floquet,
                                         parallel::Parallelism::None());
  robust::StabilityWorkspace sw;
  const config1_pid::DesignMetrics m = model.Evaluate(control::AxisControllerOptions{}, {}, &sw);
  const EvaluatorRegistry registry = BuiltinEvaluators();
  GridWorkspace ws;
  const std::vector<std::pair<std::string, double>> expected = {
      {"ncv_levitation_ratio", m.kp_over_levitation},
      {"ncv_min_bending_damping_ratio", m.min_bending_damping_ratio},
      {"ncv_peak_sensitivity", m.peak_sensitivity},
      {"ncv_max_amb_current_ratio", m.max_current_ratio},
      {"ncv_max_amb_force_ratio", m.max_force_ratio},
      {"ncv_min_frequency_separation", m.min_frequency_separation}};
  for (const auto& [name, value] : expected) {
    const EvaluatorInfo& e = registry.Get(name);
    const EvaluatorValue plain = e.evaluate(d, s);
    const EvaluatorValue in = e.Evaluate(d, s, &ws);
    ASSERT_TRUE(plain.ok && in.ok) << name << ": " << plain.message;
    EXPECT_NEAR(plain.value, value, 1e-12 * std::abs(value)) << name;
    EXPECT_EQ(in.value, plain.value) << name;
  }
  EXPECT_GT(m.kp_over_levitation, 1.0);  // the Table 4.5 design levitates
  EXPECT_TRUE(ws.Holds());               // one model built, kept for the next design
}

// The per-design memo of the box evaluators (GridWorkspace::design): through the design
// problem's evaluator, S, the worst exponent and three AVC values of one design come from one
// Floquet box and one AVC box, and they equal each evaluator called on its own; a second design
// through the same evaluator gets its own values (the memo follows the design key).
TEST(NcvNominalEvaluators, OneBoxPerDesignGivesEachEvaluatorsOwnValue) {
  DesignProblem p;
  p.baseline = ConfigurationOne();
  p.baseline.avc = {1.0, 1e-9};
  p.settings.robust.box.speeds_rad_s = {3000 * units::kRpmToRadPerS};
  p.settings.robust.box.torques_N_m = {0.0, 2500.0};
  p.settings.robust.box.misalignments_rad = {0.0, 4 * units::kPi / 180};
  p.settings.robust.refine_speeds = false;
  p.settings.robust.floquet.multiplier_tolerance = 1e-6;
  p.settings.avc.harmonic.num_harmonics = 2;
  p.variables = {{"kp", VariableKind::kProportionalGain, "", {}, 1e3, 1e5}};
  p.objective = {"avc_worst_rms_vibration_m", optimize::Sense::kMinimize, 1e-5};
  p.constraints = {{"worst_floquet_exponent_per_s", optimize::Bound::kLessEqual, 0.0, 0.01},
                   {"robust_stability_index", optimize::Bound::kGreaterEqual, 1.0, 0.1},
                   {"avc_robust_convergence", optimize::Bound::kLessEqual, 0.5, 0.1},
                   {"avc_worst_peak_current_A", optimize::Bound::kLessEqual, 100.0, 1.0}};
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const optimize::Problem problem = MakeProblem(p, registry);
  const std::unique_ptr<optimize::Evaluator> e = problem.make_evaluator();
  const std::vector<std::string> names = EvaluatorNames(p);
  for (double kp : {15000.0, 20000.0, 15000.0}) {
    optimize::DesignPoint x;
    x.continuous = Eigen::VectorXd::Constant(1, kp);
    optimize::Evaluation out;
    e->Evaluate(x, &out);
    Design d = p.baseline;
    d.driveline.controller.pid.kp_A_m = kp;
    std::vector<double> got = out.objectives;
    got.insert(got.end(), out.constraints.begin(), out.constraints.end());
    ASSERT_EQ(got.size(), names.size());
    for (std::size_t k = 0; k < names.size(); ++k) {
      const EvaluatorValue alone = registry.Get(names[k]).evaluate(d, p.settings);
      ASSERT_TRUE(alone.ok) << names[k] << ": " << alone.message;
      EXPECT_EQ(got[k], alone.value) << names[k] << " at kp " << kp;
    }
  }
}

// The PID study's basis rule in the design layer: with an AMB position free, a reduced model
// whose N modes would split a pair of repeated frequencies keeps the whole pair (N + 1) instead
// of refusing the design. Configuration I with 8 modes splits a pair (the study edge refuses
// it, AmbNcvRobustStudy); the same driveline under an AMB2 position variable builds the
// 9-mode model, whose basis equals the one asked for with 9 modes.
TEST(NcvNominalEvaluators, AFreeAmbPositionKeepsARepeatedPairWhole) {
  robust::NcvAmbDrivelineSpec eight = NineModes();
  eight.num_modes = 8;
  Design d;
  d.driveline = DrivelineFromNcvSpec(eight);
  EXPECT_THROW(robust::NcvAmbDriveline{NcvSpecAt(d.driveline, 0.0)}, InputError);
  const double x2 = d.driveline.ambs[1].at.x_m;
  const Design moved =
      ApplyDesign(d, {{"x2", VariableKind::kAmbPosition, "AMB2", {}, x2 - 0.5, x2 + 0.5}}, {x2});
  const robust::NcvAmbDriveline m(NcvSpecAt(moved.driveline, 0.0));
  const robust::NcvAmbDriveline nine(NineModes());
  ASSERT_EQ(m.num_modes(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(m.basis_frequencies_rad_s()[i], nine.basis_frequencies_rad_s()[i],
                1e-9 * nine.basis_frequencies_rad_s()[i]);
  }
  // A gain variable does not change the rule.
  const Design gains = ApplyDesign(d, {{"kp", VariableKind::kProportionalGain, "", {}, 1e3, 1e5}},
                                   {d.driveline.controller.pid.kp_A_m});
  EXPECT_THROW(robust::NcvAmbDriveline{NcvSpecAt(gains.driveline, 0.0)}, InputError);
}

}  // namespace
}  // namespace design::parametric
