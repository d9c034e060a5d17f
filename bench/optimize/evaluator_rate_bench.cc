// Evaluations per second of every built-in design-layer evaluator (parametric::BuiltinEvaluators),
// each on the design a study of it would use: the structural, FE closed-loop, H∞/SAVC and static
// misalignment evaluators on Configuration II (studies/drivelines/fmc_config2.toml: 4815 RPM,
// δT axis −100/0/+100 °F, the imbalance sweep at 4815 RPM, 0.05° static misalignment), the
// Floquet, reduced-model and AVC evaluators on Configuration I (the built-in 20-mode model, a
// 2 speeds × 2 torques × 2 misalignments box at 3000/4815 RPM, 0/2500 N·m, 0/4°, not refined,
// n_h = 4). Each benchmark is one evaluator on its own (evaluate(), no workspace), one design per
// iteration; the label names it, items_per_second is its rate. The co-design studies' cost per
// evaluation is the sum of the rates' inverses of the evaluators they name (less where one box
// serves several, bench/optimize/design_memo_bench.cc). Results in docs/performance.md,
// "Evaluators per second".
//
//   ./build/bench/optimize/bench_optimize_evaluator_rate --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "design/core/units.h"
#include "design/parametric/driveline.h"
#include "design/parametric/evaluators.h"
#include "design/study/amb_input.h"
#include "design/study/configuration_one.h"
#include "design/study/input.h"

namespace {

using namespace design;

struct Case {
  parametric::Design design;
  parametric::EvaluatorSettings settings;
};

Case ConfigurationTwo() {
  const study::StudyInput in = study::StudyInput::Load(std::string(DESIGN_SOURCE_DIR) +
                                                       "/studies/drivelines/fmc_config2.toml");
  Case c;
  c.design.driveline = study::ReadAmbDriveline(in.Root().Subtable("driveline")).driveline.baseline;
  c.design.avc = {1.0, 1.7e-9};
  parametric::EvaluatorSettings& s = c.settings;
  s.speed_rad_s = 4815 * units::kRpmToRadPerS;
  s.temperature_deviations_K = {-100 / 1.8, 0.0, 100 / 1.8};
  s.imbalance_sweep.speeds_rad_s = {s.speed_rad_s};
  s.static_misalignment_angle_rad = 0.05 * units::kDegToRad;
  // The run-up envelope of studies/design/fmc_codesign_envelope.toml: 24 speeds, 500-6000 RPM.
  for (int k = 0; k < 24; ++k) {
    s.savc_speeds_rad_s.push_back((500 + k * 5500.0 / 23) * units::kRpmToRadPerS);
  }
  return c;
}

Case ConfigurationOne() {
  Case c;
  c.design.driveline = parametric::DrivelineFromNcvSpec(study::ConfigurationOneSpec(),
                                                        study::ConfigurationOneController());
  c.design.avc = {1.0, 1e-9};
  parametric::EvaluatorSettings& s = c.settings;
  s.robust.box.speeds_rad_s = {3000 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  s.robust.box.torques_N_m = {0.0, 2500.0};
  s.robust.box.misalignments_rad = {0.0, 4 * units::kDegToRad};
  s.robust.refine_speeds = false;
  s.robust.floquet.multiplier_tolerance = 1e-6;
  s.sensitivity_speeds_rad_s = {0.0, 5000 * units::kRpmToRadPerS};
  s.imbalance.midspan_eccentricity_m = 2e-4;
  s.avc.harmonic.num_harmonics = 4;
  return c;
}

// The Configuration I evaluators: those that need the U-joint chain.
bool NeedsNcv(const std::string& name) {
  return name.rfind("ncv_", 0) == 0 || name.rfind("avc_", 0) == 0 ||
         name == "robust_stability_index" || name == "worst_floquet_exponent_per_s";
}

void BM_Evaluator(benchmark::State& state, const std::string& name, const Case* c,
                  const parametric::EvaluatorRegistry* registry) {
  const parametric::EvaluatorInfo& e = registry->Get(name);
  bool ok = true;
  std::string message;
  for (auto _ : state) {
    const parametric::EvaluatorValue v = e.evaluate(c->design, c->settings);
    ok = v.ok;
    message = v.message;
    benchmark::DoNotOptimize(v.value);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(name + (ok ? "" : " (failed: " + message.substr(0, 60) + ")"));
}

}  // namespace

int main(int argc, char** argv) {
  static const parametric::EvaluatorRegistry registry = parametric::BuiltinEvaluators();
  static const Case one = ConfigurationOne();
  static const Case two = ConfigurationTwo();
  for (const std::string& name : registry.Names()) {
    const Case* c = NeedsNcv(name) ? &one : &two;
    benchmark::RegisterBenchmark(("BM_Evaluator/" + name).c_str(), BM_Evaluator, name, c, &registry)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
