// Simulated seconds per wall second of the Configuration I loop (20 modes, 46 states, the
// Figs. 4.18-4.21 point: 4815 RPM, 488 N m, 6 deg, imbalance) with the sampled MHAVC input held
// over each sample, at f_s = 1 kHz and 10 kHz, two ways in the same run:
//   BM_Etdrk4        the simulator (robust::AdvanceAvcSimulation: ETDRK4, the mean loop exact,
//                    the step count chosen from the explicit part's rate),
//   BM_Rosenbrock4   a general-purpose stiff integrator on the same equations: Boost.odeint's
//                    adaptive Rosenbrock 4(3) (Shampine's L-stable coefficients; analytic
//                    Jacobian E(t)⁻¹A(t), dF/dt by central differences), restarted at every
//                    sample (the held input jumps there), tolerances set for the same accuracy.
// Both run the linear loop (saturation and contact off: the general integrator would need their
// non-smooth Jacobians). Counters: sim_s_per_wall_s (simulated seconds per wall second) and
// error = max |x − x_ref| / max |x_ref| at the end against a 64-steps-per-sample ETDRK4 run.

#include <benchmark/benchmark.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <map>
#include <memory>

#include "design/core/units.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_simulation.h"
#include "design/study/configuration_one.h"

namespace {

using namespace design;
using namespace design::robust;

constexpr double kDuration = 0.05;  // simulated per iteration [s]

struct Problem {
  std::unique_ptr<NcvAmbDriveline> driveline;
  SimulatedLoop loop;
  Eigen::VectorXd x0, U;
  int nh{2};
};

const Problem& GetProblem() {
  static const Problem p = [] {
    Problem out;
    out.driveline = std::make_unique<NcvAmbDriveline>(study::ConfigurationOneSpec());
    const NcvAmbDriveline& d = *out.driveline;
    DrivelineOperatingPoint pt;
    pt.speed_rad_s = 4815 * units::kRpmToRadPerS;
    pt.load_torque_N_m = 488;
    pt.misalignment_v_rad = 6 * units::kDegToRad;
    const control::AmbFeedback fb =
        control::UniformFeedback(d.ambs(), study::ConfigurationOneController());
    const Eigen::VectorXcd imb =
        ModalSynchronousForce(d, ReferenceExcitation(d.fe_model(), {}), pt.speed_rad_s);
    out.loop = MakeSimulatedLoop(MakeForcedLoop(d.Plant(pt, d.Kinematics(pt)), fb, imb, true), fb,
                                 pt.speed_rad_s);
    out.x0 = PeriodicOrbitStart(out.loop);
    const int na = out.loop.ports.layout.num_axes;
    out.U = Eigen::VectorXd::Zero((2 * out.nh + 1) * na);
    out.U(na) = 0.3;  // a held harmonic input: the zero-order hold jumps at every sample
    out.U(4 * na + 3) = 0.2;
    return out;
  }();
  return p;
}

AvcSimulationOptions Options(double fs, int steps) {
  AvcSimulationOptions o;
  o.duration_s = kDuration;
  o.sample_rate_Hz = fs;
  o.steps_per_sample = steps;
  o.avc = true;
  o.avc_start_s = 10;  // no update within the run: U stays as set
  o.saturation = false;
  o.contact.enabled = false;
  return o;
}

Eigen::VectorXd RunEtdrk4(const AvcSimulation& sim) {
  const Problem& p = GetProblem();
  AvcSimulationState s = sim.InitialState();
  s.x = p.x0;
  s.U = p.U;
  AdvanceAvcSimulation(sim, &s);
  return s.x;
}

const Eigen::VectorXd& Reference(double fs) {
  static std::map<double, Eigen::VectorXd> refs;
  auto it = refs.find(fs);
  if (it != refs.end()) return it->second;
  const Problem& p = GetProblem();
  const AvcSimulation sim(p.loop, Options(fs, 64 * static_cast<int>(10000 / fs)),
                          Eigen::MatrixXd::Zero(p.U.size(), p.U.size()), p.nh);
  return refs[fs] = RunEtdrk4(sim);
}

double Error(const Eigen::VectorXd& x, double fs) {
  const Eigen::VectorXd& ref = Reference(fs);
  return (x - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

void BM_Etdrk4(benchmark::State& state) {
  const double fs = static_cast<double>(state.range(0));
  const Problem& p = GetProblem();
  const AvcSimulation sim(p.loop, Options(fs, 0), Eigen::MatrixXd::Zero(p.U.size(), p.U.size()),
                          p.nh);
  Eigen::VectorXd x;
  for (auto _ : state) {
    x = RunEtdrk4(sim);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(kDuration, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps_per_sample"] = sim.steps_per_sample();
  state.counters["error"] = Error(x, fs);
}

namespace ublas = boost::numeric::ublas;
using Vec = ublas::vector<double>;
using Mat = ublas::matrix<double>;

// The same equations (AvcSimulation::Derivative) for odeint, the input held at u.
struct Rhs {
  const AvcSimulation* sim;
  const Eigen::VectorXd* u;
  const Eigen::VectorXd* held;
  void operator()(const Vec& x, Vec& dxdt, double t) const {
    const Eigen::Map<const Eigen::VectorXd> xe(&x.data()[0], x.size());
    Eigen::VectorXd d;
    sim->Derivative(t, sim->Speed(t) * t, xe, *u, *held, &d);
    for (Eigen::Index k = 0; k < d.size(); ++k) dxdt(k) = d(k);
  }
};

struct Jacobian {
  const AvcSimulation* sim;
  const Eigen::VectorXd* u;
  const Eigen::VectorXd* held;
  void operator()(const Vec& x, Mat& j, const double& t, Vec& dfdt) const {
    const int n = static_cast<int>(x.size());
    const SimulatedLoop& loop = sim->loop();
    const double phase = 2 * sim->Speed(t) * t;
    Eigen::MatrixXd e(n, n), a(n, n);
    loop.system.E->EvaluateAtPhase(phase, e);
    loop.system.A.EvaluateAtPhase(phase, a);
    const Eigen::MatrixXd ja = e.partialPivLu().solve(a);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) j(r, c) = ja(r, c);
    const double dt = 1e-7;
    Vec fp(n), fm(n);
    const Rhs f{sim, u, held};
    f(x, fp, t + dt);
    f(x, fm, t - dt);
    for (int k = 0; k < n; ++k) dfdt(k) = (fp(k) - fm(k)) / (2 * dt);
  }
};

void BM_Rosenbrock4(benchmark::State& state) {
  const double fs = static_cast<double>(state.range(0));
  const double rtol = std::pow(10.0, -static_cast<double>(state.range(1)));
  const Problem& p = GetProblem();
  const AvcSimulation sim(p.loop, Options(fs, 1), Eigen::MatrixXd::Zero(p.U.size(), p.U.size()),
                          p.nh);
  const int na = sim.num_axes();
  const double ts = 1 / fs;
  const long samples = std::lround(kDuration * fs);
  Eigen::VectorXd xe;
  std::size_t steps = 0;
  for (auto _ : state) {
    Vec x(p.x0.size());
    for (Eigen::Index k = 0; k < p.x0.size(); ++k) x(k) = p.x0(k);
    steps = 0;
    for (long s = 0; s < samples; ++s) {
      const double t = s * ts, angle = sim.Speed(t) * t;
      Eigen::VectorXd u = p.U.head(na);
      for (int k = 1; k <= p.nh; ++k)
        u += std::sin(k * angle) * p.U.segment((2 * k - 1) * na, na) +
             std::cos(k * angle) * p.U.segment(2 * k * na, na);
      const Eigen::VectorXd held = Eigen::VectorXd::Zero(na);
      steps += boost::numeric::odeint::integrate_adaptive(
          boost::numeric::odeint::make_controlled<boost::numeric::odeint::rosenbrock4<double>>(
              rtol * 1e-6, rtol),
          std::make_pair(Rhs{&sim, &u, &held}, Jacobian{&sim, &u, &held}), x, t, t + ts, ts / 4);
    }
    xe = Eigen::Map<const Eigen::VectorXd>(&x.data()[0], x.size());
    benchmark::DoNotOptimize(xe.data());
  }
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(kDuration, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps_per_sample"] = static_cast<double>(steps) / samples;
  state.counters["error"] = Error(xe, fs);
}

}  // namespace

BENCHMARK(BM_Etdrk4)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rosenbrock4)
    ->Args({1000, 6})
    ->Args({1000, 8})
    ->Args({10000, 6})
    ->Args({10000, 8})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
