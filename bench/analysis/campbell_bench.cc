// Campbell diagram benchmarks on a uniform steel shaft (2 m, 50 mm) with a 20 kg disk at
// midspan on two damped bearings, meshed into 4 ... 64 elements (6 DOFs per node). One Campbell
// point is DampedModes at one speed with the options CampbellDiagram uses (14 candidates of the
// full state matrix); its baseline, measured in the same run, is Eigen's dense eigen-solve with
// eigenvectors of a random matrix of the same state size 2n, which is the part of a point that
// no assembly or bookkeeping can remove. The whole diagram (32 speeds) on 1 and 2 threads gives
// the parallel speed-up of the solves (wall time: the tracking after them is serial; the CPU
// column is the whole process's, so CPU / wall says how many cores the run actually had).
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <cstdlib>

#include "design/analysis/campbell.h"
#include "model/beam_fixtures.h"

namespace design::analysis {
namespace {

model::RotorModel Shaft(int elements) {
  model::RotorSpec spec;
  model::SegmentSpec seg;
  seg.name = "shaft";
  seg.length_m = 2.0;
  seg.section = testing::SolidSteel(0.05, 1e-5);
  seg.num_elements = elements;
  spec.segments.push_back(seg);
  model::DiskSpec disk;
  disk.at = {0, 1.0};
  disk.mass_kg = 20.0;
  disk.polar_inertia_kg_m2 = 0.2;
  disk.transverse_inertia_kg_m2 = 0.1;
  spec.disks.push_back(disk);
  for (double x : {0.0, 2.0}) {
    model::BearingSpec b;
    b.at = {0, x};
    b.stiffness_N_m = Eigen::Matrix2d::Identity() * 1e7;
    b.damping_N_s_m = Eigen::Matrix2d::Identity() * 1e3;
    b.axial_stiffness_N_m = 1e8;
    b.torsional_stiffness_N_m_rad = x == 0.0 ? 1e4 : 0.0;  // no rigid spin mode
    spec.bearings.push_back(b);
  }
  return model::BuildRotorModel(spec);
}

CampbellOptions Options() {
  CampbellOptions o;
  o.num_branches = 8;
  return o;
}

void BM_CampbellPoint(benchmark::State& state) {
  const model::RotorModel model = Shaft(static_cast<int>(state.range(0)));
  DampedModesOptions mo = Options().modes;
  mo.max_modes = Options().num_branches + Options().extra_candidates;
  for (auto _ : state) {
    const DampedModesResult r = DampedModes(model, 300.0, mo);
    benchmark::DoNotOptimize(r.modes.data());
  }
  state.counters["dofs"] = model.num_dofs();
}
BENCHMARK(BM_CampbellPoint)
    ->RangeMultiplier(2)
    ->Range(4, 64)  // 4, 8, 16, 32, 64 elements
    ->Unit(benchmark::kMillisecond);

// The baseline: a dense eigen-solve with eigenvectors of the same state size (2 x reduced DOFs).
void BM_StateEigenSolveBaseline(benchmark::State& state) {
  const int n = 2 * Shaft(static_cast<int>(state.range(0))).num_dofs();
  std::srand(7);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
  for (auto _ : state) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(a, true);
    benchmark::DoNotOptimize(es.eigenvalues().data());
  }
  state.counters["states"] = n;
}
BENCHMARK(BM_StateEigenSolveBaseline)
    ->RangeMultiplier(2)
    ->Range(4, 64)  // 4, 8, 16, 32, 64 elements
    ->Unit(benchmark::kMillisecond);

// The whole diagram over 32 speeds, elements x threads.
void BM_CampbellDiagram(benchmark::State& state) {
  const model::RotorModel model = Shaft(static_cast<int>(state.range(0)));
  const Eigen::VectorXd speeds = Eigen::VectorXd::LinSpaced(32, 10.0, 1000.0);
  const parallel::Parallelism threads{static_cast<int>(state.range(1))};
  for (auto _ : state) {
    const CampbellResult r = CampbellDiagram(model, speeds, Options(), threads);
    benchmark::DoNotOptimize(r.branches.data());
  }
}
BENCHMARK(BM_CampbellDiagram)
    ->Args({16, 1})
    ->Args({16, 2})
    ->Args({32, 1})
    ->Args({32, 2})
    ->MeasureProcessCPUTime()  // CPU of all threads: CPU / wall is the parallelism achieved
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace design::analysis

BENCHMARK_MAIN();
