// A custom objective and constraint through the optimisation API, optimised with both drivers.
//
// The design: the stiffness k and damping c of the bearing under an unbalanced rigid rotor of
// mass m (a Jeffcott rotor on a flexible bearing), run from 100 to 600 rad/s. The objective is
// the worst whirl amplitude over the speed range,
//   X(Ω) = m e Ω² / |k − m Ω² + i c Ω|,
// and the constraint bounds the force the bearing transmits at top speed, |k + i c Ω| X ≤ F_max.
// A stiff bearing keeps X small but transmits ≈ m e Ω²; a soft one is supercritical, transmits
// little, but must be damped enough to cross the resonance. Both gains are log-scaled.
//
// The worst case over the grid is a max: kinked where the worst speed moves. COBYLA (derivative-
// free) optimises the true max; Ipopt (gradients by finite differences) optimises its log-sum-exp
// surrogate (design/optimize/smooth.h) with a temperature giving a bias below 0.1 µm, and the
// true max is reported for both.
//
//   ./build/examples/example_optimize_custom [HISTORY_DIR]

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

#include "design/optimize/optimize.h"
#include "design/optimize/smooth.h"

namespace {

using namespace design::optimize;

constexpr double kMass_kg = 5.0;
constexpr double kEccentricity_m = 20e-6;
constexpr double kForceLimit_N = 25.0;
constexpr int kSpeeds = 61;

double Speed(int i) { return 100.0 + 500.0 * i / (kSpeeds - 1); }  // rad/s

double Amplitude(double k, double c, double w) {
  return kMass_kg * kEccentricity_m * w * w /
         std::abs(std::complex<double>(k - kMass_kg * w * w, c * w));
}

// One evaluation per design point: every speed's amplitude, then the objective and constraint.
// `smooth` selects the surrogate objective (for the gradient solver).
Problem BearingProblem(bool smooth) {
  Problem p;
  p.space.continuous = {{"k", "N/m", 1e4, 1e7, Scaling::kLog, 1e6},
                        {"c", "N*s/m", 1.0, 1e4, Scaling::kLog, 100.0}};
  p.objectives = {{smooth ? "amplitude_lse" : "amplitude_max", "m", Sense::kMinimize, 1e-5}};
  p.constraints = {{"force_at_top_speed", "N", Bound::kLessEqual, kForceLimit_N, kForceLimit_N}};
  p.make_evaluator = MakeEvaluatorFactory([smooth](const DesignPoint& d, Evaluation* e) {
    const double k = d.continuous[0], c = d.continuous[1];
    Eigen::VectorXd x(kSpeeds);
    for (int i = 0; i < kSpeeds; ++i) x[i] = Amplitude(k, c, Speed(i));
    // τ ln N ≤ 1e-7 m: the surrogate overestimates the max by at most 0.1 µm.
    const double tau = 1e-7 / std::log(static_cast<double>(kSpeeds));
    e->objectives = {smooth ? SmoothMax(x, tau) : x.maxCoeff()};
    const double w = Speed(kSpeeds - 1);
    e->constraints = {std::abs(std::complex<double>(k, c * w)) * x[kSpeeds - 1]};
  });
  return p;
}

void Show(const char* title, const Problem& problem, const OptimizeResult& r) {
  std::printf("=== %s ===\n%s", title, r.FullReport(problem).c_str());
  const double k = r.best.continuous[0], c = r.best.continuous[1];
  double worst = 0.0;
  for (int i = 0; i < kSpeeds; ++i) worst = std::max(worst, Amplitude(k, c, Speed(i)));
  std::printf("true worst amplitude: %.4f um\n\n", worst * 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "";

  // Derivative-free, true max, 8 Latin-hypercube starts on 2 threads.
  const Problem exact = BearingProblem(false);
  OptimizeOptions cobyla;
  cobyla.driver.nlopt.algorithm = NloptAlgorithm::kCobyla;
  cobyla.driver.max_evaluations = 1500;
  cobyla.multistart.num_starts = 8;
  cobyla.parallelism.num_threads = 2;
  if (!dir.empty()) cobyla.history.path = dir + "/optimize_custom_cobyla.jsonl";
  const OptimizeResult a = Optimize(exact, cobyla);
  Show("NLopt COBYLA, true max", exact, a);

  // Gradient-based on the smooth surrogate, warm-started from COBYLA's design.
  const Problem smooth = BearingProblem(true);
  OptimizeOptions ipopt;
  ipopt.driver.driver = Driver::kIpopt;
  ipopt.driver.ipopt.tolerance = 1e-9;
  ipopt.driver.differences.step = 1e-7;
  ipopt.multistart.num_starts = 4;
  ipopt.parallelism.num_threads = 2;  // finite-difference points in parallel
  if (!dir.empty()) ipopt.history.path = dir + "/optimize_custom_ipopt.jsonl";
  const OptimizeResult b = Optimize(smooth, ipopt);
  Show("Ipopt, log-sum-exp surrogate", smooth, b);

  const double dk = std::abs(std::log10(a.best.continuous[0] / b.best.continuous[0]));
  const double dc = std::abs(std::log10(a.best.continuous[1] / b.best.continuous[1]));
  std::printf("designs differ by %.2e decades in k and %.2e in c\n", dk, dc);
  return a.feasible && b.feasible ? 0 : 1;
}
