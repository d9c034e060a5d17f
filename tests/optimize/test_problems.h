#pragma once
// Test problems with known optima, shared by the optimize tests.

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "design/optimize/problem.h"

namespace design::optimize::testing {

/// Rosenbrock (1960) f = (1 − x)² + 100 (y − x²)² on [−2, 2]², minimum 0 at (1, 1).
/// Start (−1.2, 1), the classic one. `calls` counts evaluator calls if given.
inline Problem Rosenbrock(std::atomic<int>* calls = nullptr) {
  Problem p;
  p.space.continuous = {{"x", "m", -2.0, 2.0, Scaling::kLinear, -1.2},
                        {"y", "m", -2.0, 2.0, Scaling::kLinear, 1.0}};
  p.objectives = {{"rosenbrock", "m^2", Sense::kMinimize, 1.0, 1.0}};
  p.make_evaluator = MakeEvaluatorFactory([calls](const DesignPoint& d, Evaluation* e) {
    if (calls) calls->fetch_add(1);
    const double x = d.continuous[0], y = d.continuous[1];
    e->objectives = {(1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x)};
  });
  return p;
}

/// Minimise x + y on the unit disk x² + y² ≤ 1 within [−2, 2]²: the optimum is
/// (−1/√2, −1/√2) with F = −√2 and the disk constraint active (Lagrange: ∇(x+y) = −λ∇g,
/// λ = 1/√2). With `gradients`, the evaluator supplies the analytic gradients.
inline Problem Disk(bool gradients = false, std::atomic<int>* calls = nullptr) {
  Problem p;
  p.space.continuous = {{"x", "m", -2.0, 2.0, Scaling::kLinear, 0.5},
                        {"y", "m", -2.0, 2.0, Scaling::kLinear, 0.3}};
  p.objectives = {{"sum", "m", Sense::kMinimize, 1.0, 1.0}};
  p.constraints = {{"disk", "m^2", Bound::kLessEqual, 1.0, 1.0}};
  p.make_evaluator = MakeEvaluatorFactory(
      [gradients, calls](const DesignPoint& d, Evaluation* e) {
        if (calls) calls->fetch_add(1);
        const double x = d.continuous[0], y = d.continuous[1];
        e->objectives = {x + y};
        e->constraints = {x * x + y * y};
        if (gradients) {
          e->objective_gradients = {Eigen::Vector2d(1.0, 1.0)};
          e->constraint_gradients = {Eigen::Vector2d(2 * x, 2 * y)};
        }
      },
      gradients);
  return p;
}

/// A bounded quadratic over a log-scaled, a linear and a bound-limited parameter:
/// F = (log10(a) − 1)² + (b − 0.3)² + (c − 2)², a ∈ [1e-3, 1e3] (log), b, c ∈ [−1, 1].
/// Minimum at a = 10, b = 0.3, c = 1 (the upper bound), F = 1.
inline Problem BoundedQuadratic() {
  Problem p;
  p.space.continuous = {{"a", "N/m", 1e-3, 1e3, Scaling::kLog},
                        {"b", "m", -1.0, 1.0, Scaling::kLinear},
                        {"c", "m", -1.0, 1.0, Scaling::kLinear}};
  p.objectives = {{"quadratic", "1", Sense::kMinimize, 1.0, 1.0}};
  p.make_evaluator = MakeEvaluatorFactory([](const DesignPoint& d, Evaluation* e) {
    const double a = std::log10(d.continuous[0]), b = d.continuous[1], c = d.continuous[2];
    e->objectives = {(a - 1) * (a - 1) + (b - 0.3) * (b - 0.3) + (c - 2) * (c - 2)};
  });
  return p;
}

}  // namespace design::optimize::testing
