// H∞ synthesis time (SynthesizeHinf: cheap start + geometric γ bisection on SB10FD, tolerance
// 1e-3) for random stable plants of 20 and 100 states (seeded), and the closed-loop norm by
// AB13DD and by the Eigen Hamiltonian bisection. After the Google Benchmark runs, when
// `octave-cli` with the control package is on the PATH, the same plants are handed to Octave's
// hinfsyn (tolgam 1e-3 x the gamma found here, timed inside Octave with tic/toc, so Octave's
// start-up is excluded) and the ratio is printed: the external reference, measured outside
// gbench in the same session (docs/performance.md). The same for the Configuration II plant
// (thesis Ch. 5: the Table 5.3 FMC driveline, 10 modes = 20 states, 6 AMB axes, at 4815 RPM,
// regularised with the Config2SynthesisDefaults weights), whose regularised plant P-hat is the
// one handed to Octave.

#include <benchmark/benchmark.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "design/hinf/norm.h"
#include "design/hinf/synthesis.h"
#include "design/parametric/config2_hinf.h"
#include "design/study/amb_input.h"
#include "design/study/input.h"

namespace design::hinf {
namespace {

// n states, 4 disturbances, 2 controls, 4 performance outputs, 2 measurements; A random with
// spectral abscissa −0.1; D12 = [0; I], D21 = [0, I] (full rank: no regularisation).
GeneralizedPlant RandomPlant(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  auto rnd = [&](int r, int c, double scale) {
    Eigen::MatrixXd x(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) x(i, j) = scale * g(rng);
    return x;
  };
  Eigen::MatrixXd A = rnd(n, n, 1.0 / std::sqrt(n));
  A -= (SpectralAbscissa(A) + 0.1) * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd D12 = Eigen::MatrixXd::Zero(4, 2), D21 = Eigen::MatrixXd::Zero(2, 4);
  D12.bottomRows(2).setIdentity();
  D21.rightCols(2).setIdentity();
  return MakeGeneralizedPlant(A, rnd(n, 4, 1.0), rnd(n, 2, 1.0), rnd(4, n, 1.0), rnd(2, n, 1.0),
                              Eigen::MatrixXd::Zero(4, 4), D12, D21, Eigen::MatrixXd::Zero(2, 2));
}

void BM_SynthesizeHinf(benchmark::State& state) {
  const GeneralizedPlant p = RandomPlant(static_cast<int>(state.range(0)), 7);
  double gamma = 0;
  int calls = 0;
  for (auto _ : state) {
    const HinfSynthesisResult r = SynthesizeHinf(p);
    gamma = r.gamma;
    calls = r.iterations;
    benchmark::DoNotOptimize(gamma);
  }
  // gamma is printed by CompareWithOctave: Debian's libbenchmark showed a second double
  // counter with the first one's value here.
  state.counters["sb10fd_calls"] = calls;
  benchmark::DoNotOptimize(gamma);
}
BENCHMARK(BM_SynthesizeHinf)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);

// The Configuration II generalised plant at 4815 RPM (its measurement in units of 0.1 mm, as
// parametric::DesignConfig2Hinf builds it).
GeneralizedPlant ConfigurationTwoPlant() {
  const study::StudyInput in = study::StudyInput::Load(std::string(DESIGN_SOURCE_DIR) +
                                                       "/studies/drivelines/fmc_config2.toml");
  const study::AmbDrivelineInput d = study::ReadAmbDriveline(in.Root().Subtable("driveline"));
  const parametric::Config2TemperatureModel model(d.driveline.baseline);
  const parametric::Config2HinfOptions options;
  return parametric::Config2GeneralizedPlant(model.PlantAt(4815.0 * 2 * M_PI / 60),
                                             options.measurement_unit_m);
}

void BM_SynthesizeConfig2(benchmark::State& state) {
  const GeneralizedPlant p = ConfigurationTwoPlant();
  const HinfSynthesisOptions o = parametric::Config2SynthesisDefaults();
  int calls = 0;
  for (auto _ : state) {
    const HinfSynthesisResult r = SynthesizeHinf(p, o);
    calls = r.iterations;
    benchmark::DoNotOptimize(r.gamma);
  }
  state.counters["sb10fd_calls"] = calls;
  state.SetLabel("Configuration II, 20 states, 6 axes");
}
BENCHMARK(BM_SynthesizeConfig2)->Unit(benchmark::kMillisecond);

void BM_ClosedLoopNorm(benchmark::State& state) {
  const GeneralizedPlant p = RandomPlant(static_cast<int>(state.range(0)), 7);
  const HinfSynthesisResult r = SynthesizeHinf(p);
  const bool bisection = state.range(1) != 0;
  for (auto _ : state) {
    const HinfNormResult n =
        bisection ? HinfNormByHamiltonianBisection(r.closed_loop) : HinfNorm(r.closed_loop);
    benchmark::DoNotOptimize(n.norm);
  }
  state.SetLabel(bisection ? "Hamiltonian bisection (Eigen)" : "AB13DD");
}
BENCHMARK(BM_ClosedLoopNorm)
    ->Args({20, 0})
    ->Args({20, 1})
    ->Args({100, 0})
    ->Unit(benchmark::kMillisecond);

std::string OctaveMatrix(const Eigen::MatrixXd& m) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) s << m(i, j) << " ";
    s << ";";
  }
  s << "]";
  return s.str();
}

// Octave's hinfsyn on `p` (our γ from `options`), best of 3 for both (tic/toc in Octave); the
// plant handed to Octave is the one we synthesised (P-hat when regularised).
void CompareOneWithOctave(const std::string& label, const GeneralizedPlant& p,
                          const HinfSynthesisOptions& options) {
  double ours = 1e300;
  HinfSynthesisResult r;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    r = SynthesizeHinf(p, options);
    ours = std::min(ours,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const GeneralizedPlant& q = r.synthesized_plant;
  std::string tag = label;
  for (char& c : tag) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  const std::string path = "/tmp/design_hinf_bench_" + tag + ".m";
  std::ofstream(path) << "pkg load control\nP = ss(" << OctaveMatrix(q.system.A) << ", "
                      << OctaveMatrix(q.system.B) << ", " << OctaveMatrix(q.system.C) << ", "
                      << OctaveMatrix(q.system.D) << ");\nbest = inf;\nfor k = 1:3\n tic; "
                      << "[K, N, GAM] = hinfsyn(P, " << q.num_measurements << ", " << q.num_controls
                      << ", 'tolgam', " << 1e-3 * r.gamma
                      << "); best = min(best, toc);\nend\nprintf('RESULT %.10g %.6g\\n', GAM, "
                         "best);\n";
  FILE* pipe = popen(("octave-cli -q --no-window-system " + path + " 2>/dev/null").c_str(), "r");
  char buf[4096];
  std::string out;
  while (pipe && fgets(buf, sizeof buf, pipe)) out += buf;
  if (pipe) pclose(pipe);
  double gamma = 0, seconds = 0;
  const auto at = out.find("RESULT");
  if (at == std::string::npos ||
      std::sscanf(out.c_str() + at, "RESULT %lf %lf", &gamma, &seconds) != 2) {
    std::printf("%s: Octave gave no result\n", label.c_str());
    return;
  }
  std::printf(
      "%s: ours %.4f s (gamma %.6g, %d SB10FD calls), Octave hinfsyn %.4f s "
      "(closed-loop norm %.6g): Octave / ours = %.2f\n",
      label.c_str(), ours, r.gamma, r.iterations, seconds, gamma, seconds / ours);
}

// The external reference: Octave's hinfsyn on the same plants.
void CompareWithOctave() {
  if (std::system("command -v octave-cli >/dev/null 2>&1") != 0) {
    std::printf("octave-cli not found: no external reference\n");
    return;
  }
  for (const int n : {20, 100})
    CompareOneWithOctave("n = " + std::to_string(n), RandomPlant(n, 7), {});
  CompareOneWithOctave("Configuration II", ConfigurationTwoPlant(),
                       parametric::Config2SynthesisDefaults());
}

}  // namespace
}  // namespace design::hinf

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  design::hinf::CompareWithOctave();
  return 0;
}
