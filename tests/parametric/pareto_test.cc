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
#include <iostream>
#include <optional>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_box.h"
#include "design/robust/avc_simulation_case.h"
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

// The AVC evaluators verified in the time domain (EvaluatorSettings::avc_time_domain) through
// VerifyDesign, with no new evaluator names: Configuration I (9 modes, n_h = 2, w_eff = 10
// µm²/A²) on a 2-point box (4815 RPM, 488 N m, 0 and 6 deg). Each verification value is the
// simulation of the box's worst point by harmonic balance: equal to SimulateConvergedAvc called
// here on the worst point found by robust::EvaluateAvcOverBox (the selection and the case), and
// within the hold's effect of `front`, the continuous harmonic balance under the problem's
// settings (the numbers). The bounds are checked (a peak-current bound below the simulated value
// fails), σ is refused as not simulated, two worst points give the larger simulated level, and a
// run too short to converge fails with its reason.
TEST(ParetoVerification, TheAvcEvaluatorsAreVerifiedInTheTimeDomainAtTheBoxsWorstPoint) {
  DesignProblem p;
  p.baseline = ConfigurationOne();
  p.baseline.avc = {1.0, 1e-11};
  EvaluatorSettings& s = p.settings;
  s.robust.box.speeds_rad_s = {4815 * units::kRpmToRadPerS};
  s.robust.box.torques_N_m = {488.0};
  s.robust.box.misalignments_rad = {0.0, 6 * units::kDegToRad};
  s.robust.refine_speeds = false;
  s.avc.harmonic.num_harmonics = 2;
  const std::vector<std::string> names = {"avc_worst_rms_vibration_m", "avc_worst_peak_current_A",
                                          "avc_worst_peak_force_ratio", "avc_worst_rms_current_A"};
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const std::vector<NamedValue> at_design = EvaluateAll(p.baseline, names, registry, s);
  for (const NamedValue& v : at_design) ASSERT_TRUE(v.value.ok) << v.name << v.value.message;
  p.constraints = {{"avc_worst_rms_vibration_m", optimize::Bound::kLessEqual, 1e-4, 1e-6},
                   {"avc_worst_peak_current_A", optimize::Bound::kLessEqual,
                    0.5 * at_design[1].value.value, 0.1},
                   {"avc_worst_peak_force_ratio", optimize::Bound::kLessEqual, 2.0, 0.1}};
  ParetoVerification verify;
  verify.evaluators = names;
  verify.evaluators.push_back("avc_robust_convergence");
  verify.settings = s;
  AvcTimeDomainSettings& td = verify.settings.avc_time_domain;
  td.enabled = true;
  td.sample_rate_Hz = 10000;
  td.start_s = 1.0;
  td.update_period_s = 1.0;
  td.updates = 8;
  bool all_met = true;
  const std::vector<VerifiedValue> v =
      VerifyDesign(p.baseline, p, at_design, verify, registry, 1e-6, &all_met);
  ASSERT_EQ(v.size(), 5u);

  // The worst points by harmonic balance, directly, and their simulation.
  const robust::NcvAmbDriveline model(NineModes());
  const control::AmbFeedback fb =
      control::UniformFeedback(model.ambs(), control::AxisControllerOptions{});
  robust::AvcBoxOptions o = s.avc;
  o.weights = {p.baseline.avc};
  const robust::AvcBoxResult box =
      robust::EvaluateAvcOverBox(model, robust::ComputeBoxKinematics(model, s.robust.box), fb,
                                 robust::ReferenceExcitation(model.fe_model(), s.imbalance), o);
  ASSERT_EQ(box.points.size(), 2u);
  auto simulate = [&](const robust::AvcPoint& q) {
    robust::AvcSimulationCase c;
    c.point = q.point;
    c.num_harmonics = 2;
    c.harmonic = o.harmonic;
    c.start_on_orbit = true;
    c.simulation.duration_s = 9.0;
    c.simulation.sample_rate_Hz = 10000;
    c.simulation.avc_start_s = 1.0;
    c.simulation.update_period_s = 1.0;
    c.simulation.weights = p.baseline.avc;
    c.simulation.saturation = false;
    c.simulation.contact.enabled = false;
    return robust::SimulateConvergedAvc(model, fb, c, 1e-3);
  };
  using Of = double (*)(const robust::AvcLevelSet&);
  const Of of[] = {
      [](const robust::AvcLevelSet& l) { return l.vibration.overall_rms; },
      [](const robust::AvcLevelSet& l) { return l.current.overall_peak; },
      [](const robust::AvcLevelSet& l) { return l.force_ratio.overall_peak; },
      [](const robust::AvcLevelSet& l) { return l.current.overall_rms; },
  };
  std::vector<std::optional<robust::SimulatedAvcState>> direct_runs(box.points.size());
  for (std::size_t e = 0; e < names.size(); ++e) {
    const VerifiedValue& w = v[e];
    ASSERT_TRUE(w.value.value.ok) << names[e] << ": " << w.value.value.message;
    EXPECT_EQ(w.front, at_design[e].value.value) << names[e];
    std::size_t worst = 0;
    for (std::size_t i = 1; i < box.points.size(); ++i) {
      const robust::AvcPoint& q = box.points[i];
      const robust::AvcLevelSet l{q.vibration[0], q.current[0], q.force_ratio[0], q.coil_drive[0]};
      const robust::AvcPoint& b = box.points[worst];
      if (of[e](l) > of[e]({b.vibration[0], b.current[0], b.force_ratio[0], b.coil_drive[0]}))
        worst = i;
    }
    if (!direct_runs[worst]) direct_runs[worst] = simulate(box.points[worst]);
    const robust::SimulatedAvcState& direct = *direct_runs[worst];
    ASSERT_TRUE(direct.converged) << direct.message;
    EXPECT_EQ(w.value.value.value, of[e](direct.simulated)) << names[e];
    // The continuous worst (front) against the sampled loop: the hold's effect at 10 kHz.
    const double hold = of[e](direct.predicted), cont = of[e](direct.predicted_continuous);
    EXPECT_DOUBLE_EQ(cont, w.front) << names[e];  // the box's worst is that point
    const double rel = std::abs(w.value.value.value - w.front) / w.front;
    std::cout << "[ achieved ] " << names[e] << ": time domain " << w.value.value.value
              << ", front (continuous) " << w.front << " (" << rel << "; the hold's effect "
              << std::abs(hold - cont) / cont << ")\n  " << w.value.value.message << "\n";
    EXPECT_LT(rel, std::abs(hold - cont) / cont + 1e-3) << names[e];
  }
  EXPECT_TRUE(v[0].bounded && v[0].met);
  EXPECT_TRUE(v[1].bounded);
  EXPECT_FALSE(v[1].met);  // the bound is half the front's value
  EXPECT_TRUE(v[2].bounded && v[2].met);
  EXPECT_FALSE(v[3].bounded);
  EXPECT_TRUE(v[3].met);
  EXPECT_FALSE(v[4].value.value.ok);  // σ is not a simulated level
  EXPECT_NE(v[4].value.value.message.find("not a simulated level"), std::string::npos);
  EXPECT_FALSE(v[4].met);
  EXPECT_FALSE(all_met);

  // worst_points = 2 on the 2-point box: the largest simulated level of both points.
  ParetoVerification both = verify;
  both.evaluators = {"avc_worst_rms_vibration_m"};
  both.settings.avc_time_domain.worst_points = 2;
  const std::vector<VerifiedValue> b2 =
      VerifyDesign(p.baseline, p, at_design, both, registry, 1e-6, nullptr);
  ASSERT_TRUE(b2[0].value.value.ok) << b2[0].value.value.message;
  for (std::size_t i = 0; i < box.points.size(); ++i) {
    if (!direct_runs[i]) direct_runs[i] = simulate(box.points[i]);
  }
  EXPECT_NE(b2[0].value.value.message.find("(2 worst of the box"), std::string::npos)
      << b2[0].value.value.message;
  EXPECT_EQ(b2[0].value.value.value,
            std::max(of[0](direct_runs[0]->simulated), of[0](direct_runs[1]->simulated)));

  // Two updates do not converge: the value fails with the reason and its bound is not met.
  ParetoVerification short_run = verify;
  short_run.evaluators = {"avc_worst_rms_vibration_m"};
  short_run.settings.avc_time_domain.updates = 2;
  const std::vector<VerifiedValue> u =
      VerifyDesign(p.baseline, p, at_design, short_run, registry, 1e-6, &all_met);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_FALSE(u[0].value.value.ok);
  EXPECT_NE(u[0].value.value.message.find("has not converged"), std::string::npos)
      << u[0].value.value.message;
  EXPECT_FALSE(u[0].met);
  EXPECT_FALSE(all_met);
}

}  // namespace
}  // namespace design::parametric
