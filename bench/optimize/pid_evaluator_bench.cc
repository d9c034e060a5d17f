// Evaluations per second of the `pid_optimization` study's evaluator (Configuration I, 20 modes)
// through design::optimize::EvaluateBatch on 1 and 2 threads. One evaluation is one PID design
// over a critical set of 8 operating points (Floquet stability of the 46-state periodic closed
// loop at each) plus the nominal constraints (Table 4.6 modes, sensitivity peaks at 0 and
// 5000 RPM). The critical set is fixed here — 500, 2000, 4090 and 5000 RPM at 2500 N·m, each at
// 0° and 8° — so the cost is representative of the study's rounds (which pick their own points).
// The designs are 8 Latin-hypercube points in log kp ∈ [5e3, 1e5], log kd ∈ [10, 500]. No cache.
// Results in docs/performance.md, section "Optimisation".
//
//   ./build/bench/optimize/bench_optimize_pid_evaluator --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <cmath>

#include "design/core/units.h"
#include "design/optimize/batch.h"
#include "design/optimize/starts.h"
#include "pid_optimization_study.h"

namespace {

using namespace design;
using study::pid_optimization::CriticalPoint;

struct Fixture {
  std::unique_ptr<study::pid_optimization::PidStudyModel> model;
  std::vector<CriticalPoint> points;
  std::vector<optimize::DesignPoint> designs;
};

const Fixture& Get() {
  static const Fixture f = [] {
    Fixture x;
    robust::OperatingBox box;
    box.speeds_rad_s = {0.0};
    box.torques_N_m = {0.0, 2500.0};
    box.misalignments_rad = {0.0, 8.0 * units::kDegToRad};
    study::pid_optimization::Criteria c;
    c.sensitivity_speeds_rad_s = {0.0, 5000 * units::kRpmToRadPerS};
    floquet::FloquetOptions fo;
    fo.multiplier_tolerance = 1e-6;
    x.model = std::make_unique<study::pid_optimization::PidStudyModel>(
        robust::ConfigurationOneSpec(), box, control::AxisControllerOptions{}, c, fo,
        parallel::Parallelism{2});
    // Case index = torque index + 2 × misalignment index: (2500, 0°) = 1, (2500, 8°) = 3.
    for (double rpm : {500.0, 2000.0, 4090.0, 5000.0}) {
      for (std::size_t k : {1u, 3u}) x.points.push_back({rpm * units::kRpmToRadPerS, k});
    }
    const Eigen::MatrixXd u = optimize::LatinHypercube(8, 2, 7);
    for (int j = 0; j < u.cols(); ++j) {
      optimize::DesignPoint p;
      p.continuous = Eigen::Vector2d(5e3 * std::pow(20.0, u(0, j)), 10.0 * std::pow(50.0, u(1, j)));
      x.designs.push_back(p);
    }
    return x;
  }();
  return f;
}

void BM_PidStudyEvaluator(benchmark::State& state) {
  const Fixture& f = Get();
  const optimize::Problem problem =
      study::pid_optimization::MakeProblem(*f.model, {}, f.points, {15000.0, 175.0});
  const parallel::Parallelism par{static_cast<int>(state.range(0))};
  std::size_t evaluated = 0;
  for (auto _ : state) {
    const optimize::BatchResult r = optimize::EvaluateBatch(problem, f.designs, par);
    evaluated += r.evaluated;
    benchmark::DoNotOptimize(r.entries.data());
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(evaluated), benchmark::Counter::kIsRate);
  state.counters["floquet_points_per_s"] = benchmark::Counter(
      static_cast<double>(evaluated * f.points.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PidStudyEvaluator)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
