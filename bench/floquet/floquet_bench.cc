// Floquet engine benchmarks on synthetic driveline-shaped loops (46 and 100 states, AMB poles
// near -1e4 1/s, 2 Omega and 4 Omega terms) at 100, 1000 and 5000 RPM, with two periodic parts:
// variant 0 a full random periodic stiffness (2% of ||K||), variant 1 an NCV-shaped one acting
// through 16 coupling coordinates (0.5% of ||K||, rank 16; see driveline_like_system.h); variant 2
// is variant 0 in badly scaled units (states scaled by decades from 1e-9 to 1e9). Every
// timed method reports, as counters, the accuracy it reached against a tight DOPRI 5(4) reference
// computed in the same run (max |mu - mu_ref| over multipliers with |mu| >= 0.05), and the step
// loop reports its flop rate next to the measured single-core GEMM rate.
#include <benchmark/benchmark.h>

#include <map>
#include <tuple>

#include "design/floquet/floquet.h"
#include "floquet/driveline_like_system.h"

namespace design::floquet {
namespace {

struct Case {
  PreparedSystem system;
  FloquetResult reference;
};

// The low-rank system at 2% is parametrically unstable at 1000 RPM (rho = 3.3); 0.5% keeps all
// benchmark speeds stable, which is the regime the step-count control is tuned for.
constexpr double kLowRankFraction = 0.005;

const Case& GetCase(int n, int rpm, int variant = 0) {
  static std::map<std::tuple<int, int, int>, Case> cache;
  auto it = cache.find({n, rpm, variant});
  if (it == cache.end()) {
    // Variant 2: the full system in badly scaled units (decades 1e-9 ... 1e9 per state).
    PreparedSystem sys(variant == 0 ? testing::DrivelineLikeSystem(n, rpm)
                       : variant == 1
                           ? testing::DrivelineLikeLowRankSystem(n, rpm, 16, kLowRankFraction)
                           : testing::DiagonalSimilarity(testing::DrivelineLikeSystem(n, rpm),
                                                         testing::DecadeScales(n)));
    FloquetWorkspace ws(sys);
    FloquetOptions o;
    o.method = Method::kDormandPrince54;
    o.dopri.relative_tolerance = 1e-13;
    o.associate_nominal_modes = false;
    FloquetResult ref = AnalyzeFloquet(sys, o, &ws);
    it =
        cache.emplace(std::make_tuple(n, rpm, variant), Case{std::move(sys), std::move(ref)}).first;
  }
  return it->second;
}

// The yardstick: C = A B for n x n, one core.
void BM_Gemm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n), b = Eigen::MatrixXd::Random(n, n), c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOPS"] = benchmark::Counter(
      2.0 * n * n * n, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_Gemm)->Arg(23)->Arg(46)->Arg(50)->Arg(100)->Arg(200);

// Full adaptive analysis as a caller sees it: default options (1e-8 on near-unit multipliers),
// fresh workspace each time (includes every exponential), then the sweep case with a warm
// workspace (factors cached: same E0, A0, T). `richardson` false is the previous default.
void Analyze(benchmark::State& state, Method method, bool warm, bool richardson = true) {
  const int n = static_cast<int>(state.range(0)), rpm = static_cast<int>(state.range(1));
  const Case& c = GetCase(n, rpm, static_cast<int>(state.range(2)));
  FloquetOptions o;
  o.method = method;
  o.richardson_extrapolation = richardson;
  o.associate_nominal_modes = false;
  FloquetWorkspace ws(c.system);
  FloquetResult r;
  if (warm) r = AnalyzeFloquet(c.system, o, &ws);
  for (auto _ : state) {
    if (!warm) ws.ClearCache();
    r = AnalyzeFloquet(c.system, o, &ws);
    benchmark::DoNotOptimize(r.spectral_radius);
  }
  state.counters["steps"] = r.steps;
  state.counters["monodromies"] = r.monodromies_computed;
  state.counters["err_vs_ref"] = MaxMultiplierDistance(c.reference, r, 0.05);
  state.counters["err_estimate"] = r.estimated_multiplier_error;
  state.counters["converged"] = r.status == FloquetStatus::kConverged;
}
void BM_AnalyzeExpRK4(benchmark::State& s) { Analyze(s, Method::kExponentialRK4, false); }
void BM_AnalyzeExpRK4Plain(benchmark::State& s) {
  Analyze(s, Method::kExponentialRK4, false, false);
}
void BM_AnalyzeExpRK4Warm(benchmark::State& s) { Analyze(s, Method::kExponentialRK4, true); }
void BM_AnalyzeLawson4(benchmark::State& s) { Analyze(s, Method::kLawson4, false); }
void BM_AnalyzeMagnus4(benchmark::State& s) { Analyze(s, Method::kMagnus4, false); }
void BM_AnalyzeAutomatic(benchmark::State& s) { Analyze(s, Method::kAutomatic, false); }
void BM_AnalyzeRK4(benchmark::State& s) { Analyze(s, Method::kRungeKutta4, false); }
void BM_ReferenceDopri(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), rpm = static_cast<int>(state.range(1));
  const Case& c = GetCase(n, rpm, static_cast<int>(state.range(2)));
  FloquetOptions o;
  o.method = Method::kDormandPrince54;
  o.dopri.relative_tolerance = 1e-10;  // a practical tight setting, timed against the 1e-13 one
  o.associate_nominal_modes = false;
  FloquetWorkspace ws(c.system);
  FloquetResult r;
  for (auto _ : state) {
    r = AnalyzeFloquet(c.system, o, &ws);
    benchmark::DoNotOptimize(r.spectral_radius);
  }
  state.counters["steps"] = r.steps;
  state.counters["err_vs_ref"] = MaxMultiplierDistance(c.reference, r, 0.05);
}
#define DRIVELINE_CASES(V)   \
  ->Args({46, 100, V})       \
      ->Args({46, 1000, V})  \
      ->Args({46, 5000, V})  \
      ->Args({100, 1000, V}) \
      ->Args({100, 5000, V})
#define REFERENCE_CASES(V) ->Args({46, 1000, V})->Args({46, 5000, V})->Args({100, 1000, V})
BENCHMARK(BM_AnalyzeExpRK4)
DRIVELINE_CASES(0) DRIVELINE_CASES(1)->Args({46, 1000, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeMagnus4)
DRIVELINE_CASES(0) DRIVELINE_CASES(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeAutomatic)
DRIVELINE_CASES(0) DRIVELINE_CASES(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeExpRK4Plain)
DRIVELINE_CASES(0) DRIVELINE_CASES(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeExpRK4Warm)
REFERENCE_CASES(0) REFERENCE_CASES(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeLawson4)
    ->Args({46, 1000, 0})
    ->Args({46, 5000, 0})
    ->Args({46, 1000, 1})
    ->Args({46, 5000, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeRK4) REFERENCE_CASES(0) REFERENCE_CASES(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceDopri) REFERENCE_CASES(0) REFERENCE_CASES(1)->Unit(benchmark::kMillisecond);

// The step loop alone: one monodromy with a fixed step count and prebuilt factors; reports
// the flop rate of the products it performs (ETDRK4 forms U with 10 n^2 r + n^3 multiply-adds
// per step, Lawson with 7 n^2 r + n^3; r = n/2 active rows).
void StepLoop(benchmark::State& state, Method method) {
  const int n = static_cast<int>(state.range(0)), steps = static_cast<int>(state.range(1));
  const Case& c = GetCase(n, 1000);
  const ExponentialFactors f(c.system, steps, method);
  MonodromyWorkspace ws(c.system);
  Eigen::MatrixXd phi(n, n);
  for (auto _ : state) {
    ComputeMonodromy(c.system, f, &ws, phi);
    benchmark::DoNotOptimize(phi.data());
  }
  const double r = c.system.num_active_rows();
  const double per_step =
      2.0 * ((method == Method::kExponentialRK4 ? 10.0 : 7.0) * n * n * r + double(n) * n * n);
  state.counters["GFLOPS"] = benchmark::Counter(
      per_step * steps, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
  Eigen::EigenSolver<Eigen::MatrixXd> es(phi, false);
  state.counters["err_vs_ref"] = MaxMultiplierDistance(c.reference, es.eigenvalues(), 0.05);
}
void BM_StepLoopExpRK4(benchmark::State& s) { StepLoop(s, Method::kExponentialRK4); }
void BM_StepLoopLawson4(benchmark::State& s) { StepLoop(s, Method::kLawson4); }
BENCHMARK(BM_StepLoopExpRK4)
    ->Args({46, 256})
    ->Args({100, 256})
    ->Args({46, 32})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepLoopLawson4)->Args({46, 256})->Args({100, 256})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace design::floquet

BENCHMARK_MAIN();
