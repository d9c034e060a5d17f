// What the per-design memo of the box evaluators saves: one design of the joint Configuration I
// problem (studies/design/config1_avc_pid.toml's evaluators: the worst Floquet exponent and S,
// the MHAVC σ, the worst converged RMS vibration and peak current) on the 9-mode model over a
// small box (3000 / 4815 RPM × 0 / 2500 N·m × 0 / 4°, n_h = 2), evaluated
//   arg 0: each evaluator on its own (evaluate(): every one re-evaluates its box — the cost
//          before the memo),
//   arg 1: through the design problem's evaluator (one GridWorkspace keyed by the design: the
//          Floquet box once for S and the exponent, the AVC box once for the three AVC values).
// Same values either way (tests/parametric/floquet_evaluators_test.cc). Results in
// docs/performance.md, section "Box evaluators: one box per design".
//
//   ./build/bench/optimize/bench_optimize_design_memo --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include "design/core/units.h"
#include "design/optimize/batch.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/driveline.h"
#include "design/study/configuration_one.h"

namespace {

using namespace design;

parametric::DesignProblem JointProblem() {
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;
  parametric::DesignProblem p;
  p.baseline.driveline = parametric::DrivelineFromNcvSpec(spec);
  p.baseline.avc = {1.0, 1e-9};
  robust::OperatingBox& box = p.settings.robust.box;
  box.speeds_rad_s = {3000 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  box.torques_N_m = {0.0, 2500.0};
  box.misalignments_rad = {0.0, 4 * units::kDegToRad};
  p.settings.robust.refine_speeds = false;
  p.settings.robust.floquet.multiplier_tolerance = 1e-6;
  p.settings.imbalance.midspan_eccentricity_m = 2e-4;
  p.settings.avc.harmonic.num_harmonics = 2;
  p.variables = {{"kp",
                  parametric::VariableKind::kProportionalGain,
                  "",
                  {},
                  1e3,
                  1e5,
                  optimize::Scaling::kLog}};
  p.objective = {"avc_worst_rms_vibration_m", optimize::Sense::kMinimize, 1e-5};
  p.constraints = {{"worst_floquet_exponent_per_s", optimize::Bound::kLessEqual, -0.01, 0.01},
                   {"robust_stability_index", optimize::Bound::kGreaterEqual, 1.0, 0.1},
                   {"avc_robust_convergence", optimize::Bound::kLessEqual, 0.5, 0.1},
                   {"avc_worst_peak_current_A", optimize::Bound::kLessEqual, 2.5, 1.0}};
  return p;
}

void BM_JointProblemDesign(benchmark::State& state) {
  const parametric::DesignProblem p = JointProblem();
  const parametric::EvaluatorRegistry registry = parametric::BuiltinEvaluators();
  const std::vector<std::string> names = parametric::EvaluatorNames(p);
  const optimize::Problem problem = parametric::MakeProblem(p, registry);
  const bool memo = state.range(0) == 1;
  double kp = 15000;
  for (auto _ : state) {
    kp *= 1.0001;  // a new design each time: nothing carried over between iterations
    if (memo) {
      const std::unique_ptr<optimize::Evaluator> e = problem.make_evaluator();
      optimize::DesignPoint x;
      x.continuous = Eigen::VectorXd::Constant(1, kp);
      optimize::Evaluation out;
      e->Evaluate(x, &out);
      benchmark::DoNotOptimize(out);
    } else {
      parametric::Design d = p.baseline;
      d.driveline.controller.pid.kp_A_m = kp;
      for (const std::string& n : names) {
        benchmark::DoNotOptimize(registry.Get(n).evaluate(d, p.settings));
      }
    }
  }
  state.SetLabel(memo ? "one box per design" : "each evaluator its own box");
}
BENCHMARK(BM_JointProblemDesign)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
