// Gradient checks of the smooth evaluators the gradient-based drivers (SLSQP, Ipopt) are used
// with: the central finite differences the drivers take through the design problem (every
// evaluation rebuilds the FE model from the design point) against derivatives in closed form:
//  - shaft mass m = ρ π L (D t − t²): ∂m/∂D = ρ π L t, ∂m/∂t = ρ π L (D − 2t);
//  - first bending frequency of a pinned-pinned Euler-Bernoulli tube, f ∝ √(ro² + ri²):
//    ∂ln f/∂D = (ro + ri) / (2 (ro² + ri²)), ∂ln f/∂t = −ri / (ro² + ri²);
//  - first torsion frequency of a fixed-free FMC tube [θ/−θ/−90/90], ω ∝ √G*, G* = A66/t, with
//    ∂Q̄66/∂θ = ½ sin 4θ (Q11 + Q22 − 2 Q12 − 4 Q66) (CLT, the ±θ plies; the 90° plies do not
//    move): ∂ln ω/∂θ = ½ ∂ln G*/∂θ.
// And Ipopt on the minimum-mass tube of design_problem_test.cc reaches the same closed-form
// optimum as COBYLA.

#include <gtest/gtest.h>

#include <cmath>

#include "design/optimize/gradient.h"
#include "design/parametric/design_problem.h"
#include "test_designs.h"

namespace design::parametric {
namespace {

using namespace test_designs;

// The FE frequencies carry a discretisation error of ~1e-5 (16-24 elements) that varies
// smoothly with the design, so their derivatives agree with the beam formulas to about that;
// the mass is exact.
constexpr double kMassTolerance = 1e-7;
constexpr double kFrequencyTolerance = 2e-4;

// The finite-difference gradients of `p`'s objective and constraints at `values` (physical).
optimize::Evaluation Differences(const DesignProblem& p, const std::vector<double>& values) {
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const optimize::Problem problem = MakeProblem(p, registry);
  const std::unique_ptr<optimize::Evaluator> e = problem.make_evaluator();
  optimize::FiniteDifferenceOptions fd;
  fd.step = 1e-5;
  return optimize::FiniteDifferenceGradients(problem, *e, nullptr,
                                             MakeDesignPoint(p.variables, values), fd);
}

double Rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(EvaluatorGradients, MassAndBendingFrequencyAgainstTubeFormulas) {
  DesignProblem p;
  p.baseline = AluminiumTube(24);
  p.variables = {{"od", VariableKind::kOuterDiameter, "tube", {}, 0.05, 0.2},
                 {"wall", VariableKind::kWallThickness, "tube", {}, 1e-3, 5e-3}};
  p.objective = {"shaft_mass_kg", optimize::Sense::kMinimize, 1.0};
  p.constraints = {{"first_bending_frequency_Hz", optimize::Bound::kGreaterEqual, 10.0, 1.0}};
  const double D = 0.1143, t = 1.651e-3, ro = D / 2, ri = ro - t;
  const optimize::Evaluation e = Differences(p, {D, t});
  ASSERT_EQ(e.objective_gradients.size(), 1u);
  const double rho = 2800;
  EXPECT_LT(Rel(e.objective_gradients[0](0), rho * kPi * kLength * t), kMassTolerance);
  EXPECT_LT(Rel(e.objective_gradients[0](1), rho * kPi * kLength * (D - 2 * t)), kMassTolerance);
  const double f = e.constraints[0];
  const double dlnf_dD = (ro + ri) / (2 * (ro * ro + ri * ri));
  const double dlnf_dt = -ri / (ro * ro + ri * ri);
  const double fd_D = e.constraint_gradients[0](0) / f, fd_t = e.constraint_gradients[0](1) / f;
  std::cout << "[ achieved ] d ln f/dD " << Rel(fd_D, dlnf_dD) << ", d ln f/dt "
            << Rel(fd_t, dlnf_dt) << " (relative)\n";
  EXPECT_LT(Rel(fd_D, dlnf_dD), kFrequencyTolerance);
  EXPECT_LT(Rel(fd_t, dlnf_dt), kFrequencyTolerance);
}

TEST(EvaluatorGradients, TorsionFrequencyAgainstPlyAngleCalculus) {
  const double theta = 30 * kDeg, ply = 0.772e-3;
  DesignProblem p;
  p.baseline = FmcTube(theta, ply);
  p.variables = {{"theta", VariableKind::kPlyAngle, "FMC", {0, 1}, 10 * kDeg, 80 * kDeg}};
  p.objective = {"first_torsion_frequency_Hz", optimize::Sense::kMaximize, 100.0};
  const optimize::Evaluation e = Differences(p, {theta});
  // Table 5.1 ply: El, Et, Glt, ν_lt.
  const double E1 = 115e9, E2 = 0.275e9, G12 = 0.250e9, nu12 = 0.38;
  const double nu21 = nu12 * E2 / E1, den = 1 - nu12 * nu21;
  const double Q11 = E1 / den, Q22 = E2 / den, Q12 = nu12 * E2 / den, Q66 = G12;
  const double s = std::sin(theta), c = std::cos(theta);
  const double qbar66 =
      (Q11 + Q22 - 2 * Q12 - 2 * Q66) * s * s * c * c + Q66 * (s * s * s * s + c * c * c * c);
  const double dqbar66 = 0.5 * std::sin(4 * theta) * (Q11 + Q22 - 2 * Q12 - 4 * Q66);
  // A66 = t_ply (2 Q̄66(θ) + 2 Q66): G* ∝ A66.
  const double dlnG = 2 * dqbar66 / (2 * qbar66 + 2 * Q66);
  const double f = e.objectives[0];
  const double fd = e.objective_gradients[0](0) / f;
  std::cout << "[ achieved ] d ln f_t/d theta " << fd << " vs " << 0.5 * dlnG << " ("
            << Rel(fd, 0.5 * dlnG) << " relative)\n";
  EXPECT_LT(Rel(fd, 0.5 * dlnG), kFrequencyTolerance);
}

TEST(EvaluatorGradients, IpoptFindsTheClosedFormMinimumMassTube) {
  optimize::OptimizeOptions o;
  o.driver.driver = optimize::Driver::kIpopt;
  o.driver.ipopt.tolerance = 1e-10;
  o.driver.differences.step = 1e-6;
  const DesignSolution s = SolveDesignProblem(MinimumMassTube(), BuiltinEvaluators(), o);
  ASSERT_TRUE(s.result.feasible) << s.result.message;
  const double od = MinimumMassTubeDiameter();
  std::cout << "[ achieved ] Ipopt od " << s.best_values[0] << " vs closed form " << od << " ("
            << s.result.evaluations << " evaluations)\n";
  EXPECT_NEAR(s.best_values[0] / od, 1.0, 2e-4);
}

}  // namespace
}  // namespace design::parametric
