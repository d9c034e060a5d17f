// Robust (k_p, k_d) maps of Configuration I (thesis Fig. 4.3) four ways, in the same run:
//   BM_MapBruteForce   every design over the whole box, every point to full tolerance (the
//                      baseline: EvaluateRobustStability with default options per design),
//   BM_MapFull         ComputeGainMap: S and margin everywhere, verdicts decided first and
//                      only the worst-point candidates refined (decide_verdicts_first),
//   BM_MapVerdictOnly  each design stops at its first unstable point (tried first: the worst
//                      point of the thesis design), S and margin only where S = 1,
//   BM_TraceBoundary   the k_d interval of S = 1 per k_p row by probes and bisection.
// Counters: designs, Floquet points evaluated, and `agree` = 1 if the map gives every design
// the brute-force verdict (and, for BM_MapFull, bit-identical S and worst exponent). Model: 9 or
// 20 modes (argument), box 0/2500/4815 RPM x {0, 2500} N m x {0, 8} deg; map 6 x 6 (k_p 1e3 ...
// 1e6.5 log, k_d 1 ... 1000 log), as a scaled-down Fig. 4.3.
// BM_DesignBox: one design over the refined 248-point box of studies/robust/config1_pid.toml
// (20 modes), brute force (arg 0) against decide_verdicts_first (arg 1); second argument the
// design: 0 = Table 4.5 (not robust), 1 = k_d 20 (robust).

#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <tuple>

#include "design/core/units.h"
#include "design/model/rotor_model.h"
#include "design/robust/amb_sites.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"

namespace {

using namespace design;
using namespace design::robust;

struct Case {
  std::unique_ptr<NcvAmbDriveline> driveline;
  OperatingBoxKinematics kinematics;
  std::size_t hint{0};
};

// `modes` retained modes, plain basis (static_correction 0) or with one static correction mode
// per AMB axis (1).
const Case& GetCase(int modes, int static_correction = 0) {
  static std::map<std::pair<int, int>, Case> cases;
  auto it = cases.find({modes, static_correction});
  if (it != cases.end()) return it->second;
  Case c;
  NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = modes;
  spec.static_correction = static_correction != 0;
  c.driveline = std::make_unique<NcvAmbDriveline>(spec);
  OperatingBox box;
  box.speeds_rad_s = {0.0, 2500 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  box.torques_N_m = {0.0, 2500.0};
  box.misalignments_rad = {0.0, 8 * units::kDegToRad};
  c.kinematics = ComputeBoxKinematics(*c.driveline, box);
  StabilityWorkspace ws;
  const RobustStabilityResult r = EvaluateRobustStability(
      *c.driveline, c.kinematics,
      control::UniformFeedback(c.driveline->ambs(), control::AxisControllerOptions{}), {}, &ws);
  c.hint = r.worst_point;
  return cases.emplace(std::make_pair(modes, static_correction), std::move(c)).first->second;
}

std::vector<double> LogAxis(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  return v;
}

GainMapOptions MapOptions(const Case& c, bool verdict_only) {
  GainMapOptions o;
  o.kp_A_m = LogAxis(1e3, std::pow(10.0, 6.5), 6);
  o.kd_A_s_m = LogAxis(1.0, 1000.0, 6);
  o.verdict_only = verdict_only;
  o.first_point_hint = c.hint;
  o.floquet.multiplier_tolerance = 1e-6;
  return o;
}

// The baseline: every design of the map over the whole box, every point to full tolerance.
GainMapResult BruteForceMap(const Case& c) {
  const GainMapOptions o = MapOptions(c, false);
  const int nr = static_cast<int>(o.kp_A_m.size()), nc = static_cast<int>(o.kd_A_s_m.size());
  GainMapResult out;
  out.index.resize(nr, nc);
  out.worst_exponent_per_s.resize(nr, nc);
  out.robust.resize(nr, nc);
  out.points_evaluated.resize(nr, nc);
  StabilityWorkspace ws;
  for (int i = 0; i < nr; ++i) {
    for (int j = 0; j < nc; ++j) {
      control::AxisControllerOptions k;
      k.pid.kp_A_m = o.kp_A_m[i];
      k.pid.kd_A_s_m = o.kd_A_s_m[j];
      RobustStabilityOptions ro;
      ro.floquet = o.floquet;
      const RobustStabilityResult r = EvaluateRobustStability(
          *c.driveline, c.kinematics, control::UniformFeedback(c.driveline->ambs(), k), ro, &ws);
      out.index(i, j) = r.index;
      out.worst_exponent_per_s(i, j) = r.worst_exponent_per_s;
      out.robust(i, j) = r.robustly_stable ? 1 : 0;
      out.points_evaluated(i, j) = static_cast<int>(r.evaluated);
    }
  }
  return out;
}

const GainMapResult& BruteForceMapOnce(const Case& c) {
  static std::map<const Case*, GainMapResult> maps;
  auto it = maps.find(&c);
  if (it == maps.end()) it = maps.emplace(&c, BruteForceMap(c)).first;
  return it->second;
}

void BM_MapBruteForce(benchmark::State& state) {
  const Case& c = GetCase(static_cast<int>(state.range(0)));
  GainMapResult r;
  for (auto _ : state) r = BruteForceMap(c);
  state.counters["designs"] = static_cast<double>(r.robust.size());
  state.counters["points"] = r.points_evaluated.sum();
  state.counters["robust_designs"] = r.robust.sum();
}

void BM_MapFull(benchmark::State& state) {
  const Case& c = GetCase(static_cast<int>(state.range(0)));
  GainMapResult r;
  for (auto _ : state) r = ComputeGainMap(*c.driveline, c.kinematics, MapOptions(c, false));
  const GainMapResult& brute = BruteForceMapOnce(c);
  state.counters["designs"] = static_cast<double>(r.robust.size());
  state.counters["points"] = r.points_evaluated.sum();
  state.counters["robust_designs"] = r.robust.sum();
  state.counters["agree"] =
      (r.robust.array() == brute.robust.array()).all() &&
              (r.index.array() == brute.index.array()).all() &&
              (r.worst_exponent_per_s.array() == brute.worst_exponent_per_s.array()).all()
          ? 1
          : 0;
}

void BM_MapVerdictOnly(benchmark::State& state) {
  const Case& c = GetCase(static_cast<int>(state.range(0)));
  GainMapResult r;
  for (auto _ : state) r = ComputeGainMap(*c.driveline, c.kinematics, MapOptions(c, true));
  const GainMapResult& brute = BruteForceMapOnce(c);
  state.counters["designs"] = static_cast<double>(r.robust.size());
  state.counters["points"] = r.points_evaluated.sum();
  state.counters["robust_designs"] = r.robust.sum();
  state.counters["agree"] = (r.robust.array() == brute.robust.array()).all() ? 1 : 0;
}

void BM_DesignBox(benchmark::State& state) {
  const Case& c = GetCase(20, static_cast<int>(state.range(2)));
  control::AxisControllerOptions k;  // Table 4.5
  if (state.range(1) == 1) k.pid.kd_A_s_m = 20.0;
  const control::AmbFeedback fb = control::UniformFeedback(c.driveline->ambs(), k);
  OperatingBox box = DefaultBox(6, 2, 2);
  box.speeds_rad_s = RefineSpeedsAtCombinations(*c.driveline, fb, box.speeds_rad_s);
  const OperatingBoxKinematics kin = ComputeBoxKinematics(*c.driveline, box);
  RobustStabilityOptions ro;
  ro.floquet.multiplier_tolerance = 1e-6;
  ro.decide_verdicts_first = state.range(0) == 1;
  RobustStabilityResult r;
  for (auto _ : state) {
    StabilityWorkspace ws;
    r = EvaluateRobustStability(*c.driveline, kin, fb, ro, &ws);
  }
  state.counters["points"] = static_cast<double>(r.evaluated);
  state.counters["S"] = r.index;
  state.counters["worst_exponent"] = r.worst_exponent_per_s;
  state.counters["recomputed"] = static_cast<double>(r.recomputed);
  state.counters["states"] = 2.0 * c.driveline->num_modes() + 6.0;
}

void BM_TraceBoundary(benchmark::State& state) {
  const Case& c = GetCase(static_cast<int>(state.range(0)));
  RobustRegionOptions o;
  o.kp_A_m = LogAxis(1e3, std::pow(10.0, 6.5), 6);
  o.coarse_points = 6;
  o.kd_relative_tolerance = 0.05;
  o.floquet.multiplier_tolerance = 1e-6;
  std::vector<RobustRow> rows;
  for (auto _ : state) rows = TraceRobustRegion(*c.driveline, c.kinematics, o);
  double points = 0, designs = 0;
  for (const RobustRow& r : rows) {
    points += static_cast<double>(r.points_evaluated);
    designs += r.designs_evaluated;
  }
  state.counters["designs"] = designs;
  state.counters["points"] = points;
}

// One operating point of the 20-mode closed loop under the Table 4.5 design (2500 N m; speed
// and misalignment from the arguments), analysed as the robust sweeps do (tolerance 1e-6, no
// mode association, fresh workspace) by ETDRK4 (method 0), Gauss-Magnus (1) or kAutomatic (2),
// against DOPRI 5(4) at rtol 1e-12 computed once per point. Counters: steps of the finest level,
// `err_vs_ref` = the worst watched multiplier's distance to the reference.
struct PointCase {
  floquet::PreparedSystem system;
  floquet::FloquetResult reference;
};

const PointCase& GetPoint(int rpm, int deg) {
  static std::map<std::pair<int, int>, std::unique_ptr<PointCase>> points;
  auto& slot = points[{rpm, deg}];
  if (slot) return *slot;
  const Case& c = GetCase(20);
  DrivelineOperatingPoint p;
  p.speed_rad_s = rpm * units::kRpmToRadPerS;
  p.load_torque_N_m = 2500.0;
  p.misalignment_v_rad = deg * units::kDegToRad;
  const DrivelinePeriodicPlant plant = c.driveline->Plant(p, c.driveline->Kinematics(p));
  const control::AmbFeedback feedback =
      control::UniformFeedback(c.driveline->ambs(), control::AxisControllerOptions{});
  floquet::PreparedSystem system(ClosedLoopSystem(plant, feedback));
  floquet::FloquetOptions o;
  o.method = floquet::Method::kDormandPrince54;
  o.associate_nominal_modes = false;
  floquet::FloquetWorkspace ws(system);
  const floquet::FloquetResult ref = floquet::AnalyzeFloquet(system, o, &ws);
  slot = std::make_unique<PointCase>(PointCase{std::move(system), ref});
  return *slot;
}

void BM_ConfigOnePoint(benchmark::State& state) {
  const PointCase& c = GetPoint(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const floquet::Method methods[] = {floquet::Method::kExponentialRK4, floquet::Method::kMagnus4,
                                     floquet::Method::kAutomatic};
  floquet::FloquetOptions o;
  o.method = methods[state.range(2)];
  o.multiplier_tolerance = 1e-6;
  o.associate_nominal_modes = false;
  floquet::FloquetResult r;
  for (auto _ : state) {
    floquet::FloquetWorkspace ws(c.system);
    r = floquet::AnalyzeFloquet(c.system, o, &ws);
    benchmark::DoNotOptimize(r.spectral_radius);
  }
  state.SetLabel(floquet::MethodName(r.method));
  state.counters["steps"] = r.steps;
  state.counters["err_vs_ref"] = floquet::MaxMultiplierDistance(c.reference, r, o.watch_radius);
  state.counters["err_estimate"] = r.estimated_multiplier_error;
}
// One operating point of Configuration I under the Table 4.5 design vs the model order: `modes`
// retained modes of the plain basis (0: every mode of the FE model), the point as in
// BM_ConfigOnePoint (2500 N m; speed and misalignment from the arguments), tolerance 1e-6 as
// the robust sweeps use, fresh workspace; eigen-solver 0 = dense (today's analysis), 1 = the
// dominant subspace, 2 = kAutomatic. Counters: states, periodic rank, subspace dimension, steps,
// and the dominant subspace's distance to the dense multipliers (|mu| >= 0.25) measured once.
struct OrderCase {
  std::unique_ptr<NcvAmbDriveline> driveline;
  std::unique_ptr<floquet::PreparedSystem> system;
  floquet::FloquetResult dense;
};

const OrderCase& GetOrderPoint(int modes, int rpm, int deg) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<OrderCase>> cache;
  auto& slot = cache[{modes, rpm, deg}];
  if (slot) return *slot;
  auto c = std::make_unique<OrderCase>();
  NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.complete_repeated_groups = true;
  if (modes == 0) {
    spec.num_modes = 1;
    spec.num_modes = NcvAmbDriveline(spec).fe_model().num_dofs();
  } else {
    spec.num_modes = modes;
  }
  c->driveline = std::make_unique<NcvAmbDriveline>(spec);
  DrivelineOperatingPoint p;
  p.speed_rad_s = rpm * units::kRpmToRadPerS;
  p.load_torque_N_m = 2500.0;
  p.misalignment_v_rad = deg * units::kDegToRad;
  const control::AmbFeedback feedback =
      control::UniformFeedback(c->driveline->ambs(), control::AxisControllerOptions{});
  c->system = std::make_unique<floquet::PreparedSystem>(
      ClosedLoopSystem(c->driveline->Plant(p, c->driveline->Kinematics(p)), feedback));
  floquet::FloquetOptions o;
  o.multiplier_tolerance = 1e-6;
  o.associate_nominal_modes = false;
  o.eigen_solver = floquet::EigenSolver::kDense;
  floquet::FloquetWorkspace ws(*c->system);
  c->dense = floquet::AnalyzeFloquet(*c->system, o, &ws);
  slot = std::move(c);
  return *slot;
}

void BM_ConfigOnePointOrder(benchmark::State& state) {
  const OrderCase& c =
      GetOrderPoint(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                    static_cast<int>(state.range(2)));
  const floquet::EigenSolver solvers[] = {floquet::EigenSolver::kDense,
                                          floquet::EigenSolver::kDominantSubspace,
                                          floquet::EigenSolver::kAutomatic};
  floquet::FloquetOptions o;
  o.multiplier_tolerance = 1e-6;
  o.associate_nominal_modes = false;
  o.eigen_solver = solvers[state.range(3)];
  floquet::FloquetResult r;
  for (auto _ : state) {
    floquet::FloquetWorkspace ws(*c.system);
    r = floquet::AnalyzeFloquet(*c.system, o, &ws);
    benchmark::DoNotOptimize(r.spectral_radius);
  }
  state.SetLabel(std::string(floquet::EigenSolverName(r.eigen_solver_used)) + "/" +
                 floquet::MethodName(r.method));
  state.counters["states"] = c.system->num_states();
  state.counters["rank"] = r.periodic_rank;
  state.counters["m"] = r.subspace_dimension;
  state.counters["steps"] = r.steps;
  state.counters["max_re"] = r.max_real_exponent_per_s;
  state.counters["vs_dense"] = floquet::MaxMultiplierDistance(c.dense, r, o.dominant_radius);
}
#define ORDER_POINTS(RPM, DEG)                                   \
  ->ArgsProduct({{20, 40, 80, 120, 0}, {RPM}, {DEG}, {0, 1, 2}}) \
      ->ArgNames({"modes", "rpm", "deg", "solver"})              \
      ->Unit(benchmark::kMillisecond)                            \
      ->Iterations(1)
BENCHMARK(BM_ConfigOnePointOrder) ORDER_POINTS(4088, 8);
BENCHMARK(BM_ConfigOnePointOrder) ORDER_POINTS(1000, 2);

#define CONFIG_ONE_POINTS(M) \
  ->Args({200, 8, M})        \
      ->Args({500, 8, M})    \
      ->Args({1000, 8, M})   \
      ->Args({1000, 2, M})   \
      ->Args({4090, 8, M})   \
      ->Args({5000, 2, M})
BENCHMARK(BM_ConfigOnePoint)
CONFIG_ONE_POINTS(0) CONFIG_ONE_POINTS(1) CONFIG_ONE_POINTS(2)->Unit(benchmark::kMillisecond);

// Where the time of one full-FE-model Floquet point goes (issue 23: would sparse FE matrices
// pay?), each stage timed alone on the full FE model (every mode retained, 334 states) at
// 4088 RPM, 2500 N m, 8 deg under the Table 4.5 gains: 0 = FE assembly (BuildRotorModel), 1 = a
// dense generalised eigen-solve of the FE (K + M, M) pair (the size of the basis problem),
// 2 = the whole reduced-model build (NcvAmbDriveline: assembly, basis, projections), 3 = the
// periodic plant (Kinematics + Plant), 4 = the closed loop as a prepared Floquet system, 5 = the
// Floquet analysis itself (tolerance 1e-6, dense, as BM_ConfigOnePointOrder), the baseline.
struct FullModelCase {
  NcvAmbDrivelineSpec spec;
  model::RotorSpec rotor;
  std::unique_ptr<NcvAmbDriveline> driveline;
  DrivelineOperatingPoint point;
  control::AmbFeedback feedback;
};

const FullModelCase& GetFullModel() {
  static const std::unique_ptr<FullModelCase> c = [] {
    auto x = std::make_unique<FullModelCase>();
    x->spec = study::ConfigurationOneSpec();
    x->spec.complete_repeated_groups = true;
    x->spec.num_modes = 1;
    x->spec.num_modes = NcvAmbDriveline(x->spec).fe_model().num_dofs();
    x->rotor = x->spec.rotor;
    AddAmbsToSpec(x->spec.ambs, &x->rotor);
    x->driveline = std::make_unique<NcvAmbDriveline>(x->spec);
    x->point.speed_rad_s = 4088 * units::kRpmToRadPerS;
    x->point.load_torque_N_m = 2500;
    x->point.misalignment_v_rad = 8 * units::kDegToRad;
    x->feedback =
        control::UniformFeedback(x->driveline->ambs(), study::ConfigurationOneController());
    return x;
  }();
  return *c;
}

void BM_FullModelStages(benchmark::State& state) {
  const FullModelCase& c = GetFullModel();
  const NcvAmbDriveline& d = *c.driveline;
  const int stage = static_cast<int>(state.range(0));
  const Eigen::MatrixXd m = d.fe_model().mass(), k = d.fe_model().stiffness();
  const DrivelinePeriodicPlant plant = d.Plant(c.point, d.Kinematics(c.point));
  const floquet::PreparedSystem system(ClosedLoopSystem(plant, c.feedback));
  floquet::FloquetOptions o;
  o.multiplier_tolerance = 1e-6;
  o.associate_nominal_modes = false;
  o.eigen_solver = floquet::EigenSolver::kDense;
  for (auto _ : state) {
    switch (stage) {
      case 0:
        benchmark::DoNotOptimize(model::BuildRotorModel(c.rotor, c.spec.build).num_dofs());
        break;
      case 1: {
        const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k + m, m);
        benchmark::DoNotOptimize(es.eigenvalues()(0));
        break;
      }
      case 2:
        benchmark::DoNotOptimize(NcvAmbDriveline(c.spec).num_modes());
        break;
      case 3:
        benchmark::DoNotOptimize(d.Plant(c.point, d.Kinematics(c.point)).mass.rows());
        break;
      case 4:
        benchmark::DoNotOptimize(
            floquet::PreparedSystem(ClosedLoopSystem(plant, c.feedback)).num_states());
        break;
      default: {
        floquet::FloquetWorkspace ws(system);
        benchmark::DoNotOptimize(floquet::AnalyzeFloquet(system, o, &ws).spectral_radius);
      }
    }
  }
  state.counters["fe_dofs"] = d.fe_model().num_dofs();
  state.counters["states"] = system.num_states();
}
BENCHMARK(BM_FullModelStages)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_FullModelStages)
    ->Arg(5)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime();

BENCHMARK(BM_MapBruteForce)->Arg(9)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MapFull)->Arg(9)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DesignBox)
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})
    ->ArgNames({"verdicts_first", "design", "static_correction"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_MapVerdictOnly)->Arg(9)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_TraceBoundary)->Arg(9)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
