// design/optimize/gradient.h: finite differences in the scaled box against closed-form
// gradients (linear and log-scaled parameters, at and away from the bounds), their truncation
// order, and the gradient check catching a wrong analytic gradient.

#include "design/optimize/gradient.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/core/error.h"
#include "optimize/test_problems.h"

namespace design::optimize {
namespace {

// q1 = a² b + sin(b), q2 = ln(a) b³ with a log-scaled on [0.1, 10], b linear on [−1, 2].
Problem Smooth(bool gradients, bool wrong = false) {
  Problem p;
  p.space.continuous = {{"a", "N", 0.1, 10.0, Scaling::kLog}, {"b", "m", -1.0, 2.0}};
  p.objectives = {{"q1", "N^2 m"}};
  p.constraints = {{"q2", "m^3", Bound::kLessEqual, 0.0, 1.0}};
  p.make_evaluator = MakeEvaluatorFactory(
      [gradients, wrong](const DesignPoint& d, Evaluation* e) {
        const double a = d.continuous[0], b = d.continuous[1];
        e->objectives = {a * a * b + std::sin(b)};
        e->constraints = {std::log(a) * b * b * b};
        if (gradients) {
          e->objective_gradients = {Eigen::Vector2d(2 * a * b, a * a + std::cos(b))};
          e->constraint_gradients = {
              Eigen::Vector2d(b * b * b / a, 3 * std::log(a) * b * b * (wrong ? 1.01 : 1.0))};
        }
      },
      gradients);
  return p;
}

double WorstRelative(const Evaluation& e, double a, double b) {
  const Eigen::Vector2d g1(2 * a * b, a * a + std::cos(b));
  const Eigen::Vector2d g2(b * b * b / a, 3 * std::log(a) * b * b);
  double worst = 0.0;
  for (int k = 0; k < 2; ++k) {
    worst = std::max(
        worst, std::abs(e.objective_gradients[0][k] - g1[k]) / std::max(1.0, std::abs(g1[k])));
    worst = std::max(
        worst, std::abs(e.constraint_gradients[0][k] - g2[k]) / std::max(1.0, std::abs(g2[k])));
  }
  return worst;
}

TEST(FiniteDifferences, CentralMatchClosedFormsInsideAndAtTheBounds) {
  const Problem p = Smooth(false);
  auto evaluator = p.make_evaluator();
  FiniteDifferenceOptions fd;
  fd.step = 1e-5;
  double worst_inside = 0.0, worst_bounds = 0.0;
  for (const auto& ab : {Eigen::Vector2d(0.7, 0.4), Eigen::Vector2d(3.0, -0.6)}) {
    const Evaluation e = FiniteDifferenceGradients(p, *evaluator, nullptr, {ab, {}}, fd);
    worst_inside = std::max(worst_inside, WorstRelative(e, ab[0], ab[1]));
  }
  // At the corners the one-sided differences (error O(h)) take over; steps stay in the box.
  fd.step = 1e-7;
  for (const auto& ab : {Eigen::Vector2d(0.1, 2.0), Eigen::Vector2d(10.0, -1.0)}) {
    const Evaluation e = FiniteDifferenceGradients(p, *evaluator, nullptr, {ab, {}}, fd);
    worst_bounds = std::max(worst_bounds, WorstRelative(e, ab[0], ab[1]));
  }
  std::printf("[ achieved ] central FD (h = 1e-5) vs closed form: %.3e\n", worst_inside);
  std::printf("[ achieved ] one-sided FD at the bounds (h = 1e-7) vs closed form: %.3e\n",
              worst_bounds);
  EXPECT_LE(worst_inside, 1e-8);
  EXPECT_LE(worst_bounds, 1e-5);
}

TEST(FiniteDifferences, CentralErrorIsSecondOrderForwardFirstOrder) {
  const Problem p = Smooth(false);
  auto evaluator = p.make_evaluator();
  const DesignPoint x{Eigen::Vector2d(0.7, 0.4), {}};
  auto error = [&](DifferenceScheme scheme, double h) {
    FiniteDifferenceOptions fd;
    fd.scheme = scheme;
    fd.step = h;
    return WorstRelative(FiniteDifferenceGradients(p, *evaluator, nullptr, x, fd), 0.7, 0.4);
  };
  const double central_ratio =
      error(DifferenceScheme::kCentral, 1e-2) / error(DifferenceScheme::kCentral, 5e-3);
  const double forward_ratio =
      error(DifferenceScheme::kForward, 1e-3) / error(DifferenceScheme::kForward, 5e-4);
  std::printf("[ achieved ] halving h: central error ratio %.3f (4), forward %.3f (2)\n",
              central_ratio, forward_ratio);
  EXPECT_NEAR(central_ratio, 4.0, 0.2);
  EXPECT_NEAR(forward_ratio, 2.0, 0.1);
}

TEST(GradientCheck, PassesCorrectAndCatchesWrongGradients) {
  const DesignPoint x{Eigen::Vector2d(2.0, 1.3), {}};
  GradientCheckOptions o;
  const GradientCheckResult good = CheckGradients(Smooth(true), x, o);
  std::printf("[ achieved ] %s\n", good.message.c_str());
  EXPECT_TRUE(good.ok) << good.message;
  EXPECT_LE(good.worst_error, 1e-7);
  const GradientCheckResult bad = CheckGradients(Smooth(true, true), x, o);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.worst_entry, "d constraint 'q2' / d 'b'") << bad.message;
  EXPECT_THROW(CheckGradients(Smooth(false), x, o), InputError);
  FiniteDifferenceOptions fd;
  fd.steps = {1e-6};
  auto ev = Smooth(false).make_evaluator();
  EXPECT_THROW(FiniteDifferenceGradients(Smooth(false), *ev, nullptr, x, fd), InputError);
}

}  // namespace
}  // namespace design::optimize
