// Evaluations per second of the `pid_optimization` study's evaluator (Configuration I, 20 modes)
// through design::optimize::EvaluateBatch on 1 and 2 threads. The study solves the design-layer
// problem config1_pid::MakeDesignProblem (the one `design_optimization` solves from
// studies/design/config1_pid.toml), so one evaluation is one PID design over a critical set of 8
// operating points (Floquet stability of the 46-state periodic closed loop at each) plus the
// nominal constraints (ncv_levitation_ratio, ncv_min_bending_damping_ratio,
// ncv_peak_sensitivity at 0 and 5000 RPM), each thread's reduced model built on its first
// evaluation and kept. The critical set is fixed here — 500, 2000, 4090 and 5000 RPM at
// 2500 N·m, each at 0° and 8° — so the cost is representative of the study's rounds (which pick
// their own points). The designs are 8 Latin-hypercube points in log kp ∈ [5e3, 1e5],
// log kd ∈ [10, 500].
//
// Second argument 1: the evaluator also constrains what config1_placement_pid.toml constrains —
// the AMB current and force at the Eq. 4.5 reference imbalance (e_cc = 2e-4 m, the box's 6
// speeds + 40 uniform + critical speeds, peaks refined, static-corrected basis) — and the
// frequency placement against 1x and 2x over 4815 RPM ± 5 %, so the difference of the two rows
// is what those checks cost per evaluation.
// Results in docs/performance.md, section "The Configuration I PID study's evaluator".
//
//   ./build/bench/optimize/bench_optimize_pid_evaluator --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <cmath>

#include "design/core/units.h"
#include "design/optimize/batch.h"
#include "design/optimize/starts.h"
#include "design/parametric/config1_pid.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/driveline.h"
#include "design/parametric/evaluators.h"
#include "design/study/configuration_one.h"

namespace {

using namespace design;
using parametric::config1_pid::CriticalPoint;

struct Fixture {
  std::unique_ptr<parametric::config1_pid::PidStudyModel> model;
  std::unique_ptr<parametric::config1_pid::PidStudyModel> checked;  // + the nominal checks
  std::unique_ptr<parametric::config1_pid::PidStudyModel> tracked;  // + tracked points
  std::vector<optimize::DesignPoint> placed_designs;                // gains and three AMB positions
  std::vector<CriticalPoint> points;
  std::vector<optimize::DesignPoint> designs;
};

const Fixture& Get() {
  static const Fixture f = [] {
    Fixture x;
    robust::OperatingBox box;  // config1_pid.toml's base speeds (the imbalance sweep's grid)
    for (int k = 0; k <= 5; ++k) box.speeds_rad_s.push_back(1000.0 * k * units::kRpmToRadPerS);
    box.torques_N_m = {0.0, 2500.0};
    box.misalignments_rad = {0.0, 8.0 * units::kDegToRad};
    parametric::config1_pid::Criteria c;
    c.sensitivity_speeds_rad_s = {0.0, 5000 * units::kRpmToRadPerS};
    floquet::FloquetOptions fo;
    fo.multiplier_tolerance = 1e-6;
    x.model = std::make_unique<parametric::config1_pid::PidStudyModel>(
        study::ConfigurationOneSpec(), box, control::AxisControllerOptions{}, c, fo,
        parallel::Parallelism{2});
    // The imbalance and the frequency placement as constraints (config1_placement_pid.toml's
    // bounds; the separation bound is loose, so that it costs without binding).
    c.imbalance = true;
    c.max_current_ratio = 1.0;
    c.max_force_ratio = 1.0;
    c.min_frequency_separation = 1e-6;
    c.reference_imbalance.midspan_eccentricity_m = 2e-4;
    c.imbalance_sweep.uniform_points = 40;
    c.imbalance_static_correction = true;
    c.placement = true;
    c.placement_options.operating_speed_rad_s = 4815 * units::kRpmToRadPerS;
    c.placement_options.band_fraction = 0.05;
    c.placement_options.band_points = 5;
    c.placement_options.orders = {1, 2};
    c.placement_options.max_frequency_hz = 0.0;
    c.placement_options.max_damping_ratio = 0.2;
    x.checked = std::make_unique<parametric::config1_pid::PidStudyModel>(
        study::ConfigurationOneSpec(), box, control::AxisControllerOptions{}, c, fo,
        parallel::Parallelism{2});
    c.tracked_base_speeds_rad_s = box.speeds_rad_s;
    x.tracked = std::make_unique<parametric::config1_pid::PidStudyModel>(
        study::ConfigurationOneSpec(), box, control::AxisControllerOptions{}, c, fo,
        parallel::Parallelism{2});
    // config1_placement_pid.toml's ranges.
    const Eigen::MatrixXd v = optimize::LatinHypercube(8, 5, 11);
    for (int j = 0; j < v.cols(); ++j) {
      optimize::DesignPoint p;
      p.continuous.resize(5);
      p.continuous << 5e3 * std::pow(20.0, v(0, j)), 10.0 * std::pow(50.0, v(1, j)),
          0.3 + 2.7 * v(2, j), 3.45 + 1.55 * v(3, j), 4.6 + 1.9 * v(4, j);
      x.placed_designs.push_back(p);
    }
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

// Evaluates `designs` as one batch per benchmark iteration and records evaluations per second;
// returns how many were evaluated.
std::size_t RunBatches(benchmark::State& state, const optimize::Problem& problem,
                       const std::vector<optimize::DesignPoint>& designs,
                       const parallel::Parallelism& parallelism) {
  std::size_t evaluated = 0;
  for (auto _ : state) {
    const optimize::BatchResult r = optimize::EvaluateBatch(problem, designs, parallelism);
    evaluated += r.evaluated;
    benchmark::DoNotOptimize(r.entries.data());
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(evaluated), benchmark::Counter::kIsRate);
  return evaluated;
}

// The study's critical-set problem of `model` over `space`, from the design layer.
struct LayerProblem {
  parametric::DesignProblem design;
  parametric::EvaluatorRegistry registry = parametric::BuiltinEvaluators();
  optimize::Problem problem;
  LayerProblem(const parametric::config1_pid::PidStudyModel& model,
               const parametric::config1_pid::GainSpace& space, const std::vector<double>& initial,
               const std::vector<CriticalPoint>& points)
      : design(parametric::config1_pid::MakeDesignProblem(model, space, initial, true)),
        problem(parametric::MakeCriticalSetProblem(design, registry, points)) {}
};

// Arguments: threads, nominal checks (0/1).
void BM_PidStudyEvaluator(benchmark::State& state) {
  const Fixture& f = Get();
  const bool checks = state.range(1) != 0;
  const LayerProblem p(checks ? *f.checked : *f.model, {}, {15000.0, 175.0}, f.points);
  const parallel::Parallelism par{static_cast<int>(state.range(0))};
  const std::size_t evaluated = RunBatches(state, p.problem, f.designs, par);
  state.counters["floquet_points_per_s"] = benchmark::Counter(
      static_cast<double>(evaluated * f.points.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PidStudyEvaluator)
    ->ArgNames({"threads", "checks"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What the Configuration I design space costs per evaluation on one thread, all with the nominal
// checks of config1_placement_pid.toml: 0 gains only (the baseline of the ratios, = checks:1
// above), 1 gains with tracked critical points (each evaluation refines the box speeds at the
// design's combination speeds), 2 gains and the three AMB positions (each evaluation builds its
// placement: FE mesh, basis, its static-corrected twin, kinematics, levitation limit), 3 both.
void BM_PidStudyDesignSpace(benchmark::State& state) {
  const Fixture& f = Get();
  const int mode = static_cast<int>(state.range(0));
  const bool track = mode == 1 || mode == 3, place = mode >= 2;
  parametric::config1_pid::GainSpace space;
  std::vector<double> initial = {15000.0, 175.0};
  if (place) {
    space.amb_positions = {{0, 0.3, 3.0}, {1, 3.45, 5.0}, {2, 4.6, 6.5}};
    initial.insert(initial.end(), {1.33, 3.67, 5.34});
  }
  const LayerProblem p(track ? *f.tracked : *f.checked, space, initial, f.points);
  const std::vector<optimize::DesignPoint>& designs = place ? f.placed_designs : f.designs;
  RunBatches(state, p.problem, designs, {1});
}
BENCHMARK(BM_PidStudyDesignSpace)
    ->ArgName("mode")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The nominal checks alone (imbalance sweep + frequency placement + the nominal constraints) on
// one thread: one design per iteration over an empty critical set.
void BM_PidStudyNominalChecks(benchmark::State& state) {
  const Fixture& f = Get();
  const bool checks = state.range(0) != 0;
  const parametric::config1_pid::PidStudyModel& m = checks ? *f.checked : *f.model;
  robust::StabilityWorkspace ws;
  std::size_t i = 0;
  for (auto _ : state) {
    const optimize::DesignPoint& p = f.designs[i++ % f.designs.size()];
    const parametric::config1_pid::DesignMetrics r =
        m.Evaluate(m.Controller(p.continuous[0], p.continuous[1]), {}, &ws);
    benchmark::DoNotOptimize(r.peak_sensitivity);
  }
}
BENCHMARK(BM_PidStudyNominalChecks)
    ->ArgName("checks")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
