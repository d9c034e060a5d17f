// The forced periodic steady state of Configuration I (20 modes, Table 4.5 PID, 3000 RPM,
// 2000 N m, 6 deg: imbalance + the U-joints' forcing up to 4Ω) three ways, in the same run:
//   BM_OrbitByIntegration   the reference: PeriodicOrbitByIntegration (Dormand–Prince monodromy
//                           of the augmented homogeneous system, rtol 1e-10), y to 2Ω,
//   BM_HarmonicBalanceSolve one HarmonicBalance factorisation + solve at the state truncation
//                           that matches the reference to 1e-9 (the same accuracy), y to 2Ω,
//   BM_HarmonicResponse     ComputeHarmonicResponse: truncation raised until T_yu, T_iu, Y_d, I_d
//                           settle to 1e-6, all 2 n_h + 1 = 9 input columns per axis (n_h = 4),
//                           without (arg 0) and with (arg 1) the Floquet stability check.
// Counter `error` = max |HB − integration| / max over the coefficients of y.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "design/core/units.h"
#include "design/harmonic/harmonic_balance.h"
#include "design/harmonic/periodic_orbit.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/harmonic_response.h"
#include "design/study/configuration_one.h"

namespace {

using namespace design;
using namespace design::robust;
using Complex = std::complex<double>;

struct Case {
  std::unique_ptr<NcvAmbDriveline> driveline;
  DrivelinePeriodicPlant plant;
  control::AmbFeedback feedback;
  Eigen::VectorXcd imbalance;
  floquet::PeriodicSystem loop;
  Eigen::MatrixXcd forcing;  // state forcing, harmonics 0..4 of Ω (MakeForcedLoop)
  Eigen::MatrixXd c_y;
};

const Case& GetCase() {
  static const Case c = [] {
    Case k;
    k.driveline = std::make_unique<NcvAmbDriveline>(study::ConfigurationOneSpec());
    DrivelineOperatingPoint p;
    p.speed_rad_s = 3000 * units::kRpmToRadPerS;
    p.load_torque_N_m = 2000;
    p.misalignment_v_rad = 6 * units::kDegToRad;
    k.plant = k.driveline->Plant(p, k.driveline->Kinematics(p));
    // The forcing up to 4Ω, as the reference integrates it.
    coupling::PeriodicMatrix f(k.plant.forcing.rows(), 1, 2);
    f.mutable_cos(0) = k.plant.forcing.mean();
    for (int h = 1; h <= std::min(2, k.plant.forcing.num_harmonics()); ++h) {
      f.mutable_cos(h) = k.plant.forcing.cos(h);
      f.mutable_sin(h) = k.plant.forcing.sin(h);
    }
    k.plant.forcing = f;
    k.feedback = control::UniformFeedback(k.driveline->ambs(), control::AxisControllerOptions{});
    k.imbalance = ModalSynchronousForce(
        *k.driveline, ReferenceExcitation(k.driveline->fe_model(), {}), p.speed_rad_s);
    const ForcedLoop forced = MakeForcedLoop(k.plant, k.feedback, k.imbalance, true);
    k.loop = forced.system;
    k.forcing = forced.forcing;
    k.c_y = forced.ports.C_y;
    return k;
  }();
  return c;
}

const Eigen::VectorXd& Reference() {
  static const Eigen::VectorXd ref = [] {
    floquet::DormandPrinceOptions o;
    o.relative_tolerance = 1e-12;
    o.absolute_tolerance = 1e-16;
    return harmonic::PeriodicOrbitByIntegration(GetCase().loop, 2, GetCase().forcing, GetCase().c_y,
                                                2, o)
        .coefficients;
  }();
  return ref;
}

double Error(const Eigen::VectorXd& v) {
  const Eigen::VectorXd& ref = Reference();
  return (v - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

void BM_OrbitByIntegration(benchmark::State& state) {
  const Case& c = GetCase();
  floquet::DormandPrinceOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-16;
  harmonic::IntegratedOrbit orbit;
  for (auto _ : state) {
    orbit = harmonic::PeriodicOrbitByIntegration(c.loop, 2, c.forcing, c.c_y, 2, o);
    benchmark::DoNotOptimize(orbit.coefficients.data());
  }
  state.counters["error"] = Error(orbit.coefficients);
  state.counters["steps"] = orbit.steps;
  state.counters["states"] = static_cast<double>(c.loop.num_states() + 9 + 5 * c.c_y.rows());
}
BENCHMARK(BM_OrbitByIntegration)->Unit(benchmark::kMillisecond);

void BM_HarmonicBalanceSolve(benchmark::State& state) {
  const Case& c = GetCase();
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXcd x;
  for (auto _ : state) {
    harmonic::HarmonicBalance hb({n, 2});
    hb.Factorize(c.loop);
    x = hb.Solve(c.forcing);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["error"] = Error(harmonic::StackSineCosine(c.c_y.cast<Complex>() * x, 2));
  state.counters["N"] = n;
}
BENCHMARK(BM_HarmonicBalanceSolve)->Arg(6)->Arg(10)->Arg(14)->Unit(benchmark::kMillisecond);

void BM_HarmonicResponse(benchmark::State& state) {
  const Case& c = GetCase();
  HarmonicResponseOptions o;
  o.check_stability = state.range(0) != 0;
  HarmonicResponse r;
  for (auto _ : state) {
    r = ComputeHarmonicResponse(c.plant, c.feedback, c.imbalance, o);
    benchmark::DoNotOptimize(r.T_yu.data());
  }
  state.counters["N"] = r.balance_harmonics;
  state.counters["settled"] = r.converged ? 1 : 0;
}
BENCHMARK(BM_HarmonicResponse)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
