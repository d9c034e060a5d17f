// Evaluations per second of design::optimize::EvaluateBatch on 1 and 2 threads, on a synthetic
// evaluator of realistic cost: each evaluation builds a dense 24-state system from the design
// point and computes its eigenvalues (~1 ms, like one small closed-loop model build + spectrum)
// — CPU work, no sleeping. Results in docs/performance.md, section "Optimisation".
//
//   ./build/bench/optimize/bench_optimize_batch --benchmark_min_time=2

#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "design/optimize/batch.h"
#include "design/optimize/starts.h"

namespace {

using namespace design::optimize;

// A per-thread evaluator with its own workspace (the pattern the study evaluators follow).
class SpectrumEvaluator final : public Evaluator {
 public:
  explicit SpectrumEvaluator(int states) : a_(states, states) {}
  void Evaluate(const DesignPoint& point, Evaluation* out) override {
    const Eigen::Index n = a_.rows();
    const double kp = point.continuous[0], kd = point.continuous[1];
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        a_(i, j) = std::sin(0.37 * static_cast<double>(i * n + j) + kp) / static_cast<double>(n);
      }
      a_(i, i) -= kd;
    }
    double margin = -1e300;
    for (int r = 0; r < repeats_; ++r) {
      solver_.compute(a_, /*computeEigenvectors=*/false);
      margin = std::max(margin, solver_.eigenvalues().real().maxCoeff());
      a_(0, 0) += 1e-12;
    }
    out->objectives = {margin};
    out->constraints = {};
  }
  int repeats_{1};

 private:
  Eigen::MatrixXd a_;
  Eigen::EigenSolver<Eigen::MatrixXd> solver_;
};

Problem MakeProblem(int repeats) {
  Problem p;
  p.space.continuous = {{"kp", "1", 0.1, 10.0, Scaling::kLog}, {"kd", "1", 0.0, 2.0}};
  p.objectives = {{"spectral_abscissa", "1/s"}};
  p.make_evaluator = [repeats]() -> std::unique_ptr<Evaluator> {
    auto e = std::make_unique<SpectrumEvaluator>(24);
    e->repeats_ = repeats;
    return e;
  };
  return p;
}

// Repeats chosen so that one evaluation costs about 1 ms on the development machine.
int CalibratedRepeats() {
  static const int repeats = [] {
    const Problem p = MakeProblem(1);
    auto ev = p.make_evaluator();
    const DesignPoint x{Eigen::Vector2d(1.0, 0.5), {}};
    Evaluation e;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 50; ++i) ev->Evaluate(x, &e);
    const double per =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 50;
    return std::max(1, static_cast<int>(std::lround(1e-3 / per)));
  }();
  return repeats;
}

void BM_BatchEvaluate(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int points = static_cast<int>(state.range(1));
  const Problem p = MakeProblem(CalibratedRepeats());
  std::vector<DesignPoint> batch;
  const Eigen::MatrixXd u = LatinHypercube(points, 2, 3);
  for (int j = 0; j < points; ++j) batch.push_back({p.space.ToPhysical(u.col(j)), {}});
  std::size_t evaluated = 0;
  for (auto _ : state) {
    const BatchResult r = EvaluateBatch(p, batch, design::parallel::Parallelism{threads});
    evaluated += r.evaluated;
    benchmark::DoNotOptimize(r.entries.data());
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(evaluated), benchmark::Counter::kIsRate);
  state.counters["repeats"] = CalibratedRepeats();
}
BENCHMARK(BM_BatchEvaluate)
    ->ArgsProduct({{1, 2}, {64, 256}})
    ->ArgNames({"threads", "points"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The cost of one evaluation alone (to state what "realistic cost" means in the results).
void BM_SingleEvaluation(benchmark::State& state) {
  const Problem p = MakeProblem(CalibratedRepeats());
  auto ev = p.make_evaluator();
  const DesignPoint x{Eigen::Vector2d(1.0, 0.5), {}};
  Evaluation e;
  for (auto _ : state) ev->Evaluate(x, &e);
}
BENCHMARK(BM_SingleEvaluation)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
