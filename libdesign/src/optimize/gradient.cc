#include "design/optimize/gradient.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "design/core/error.h"
#include "internal.h"

namespace design::optimize {
namespace {

using internal::Fail;

bool GoodStep(double h) { return h > 0.0 && h <= 0.1; }

}  // namespace

bool FiniteDifferenceOptions::IsValid(std::string* error) const {
  if (!GoodStep(step))
    return Fail(error, "step = " + std::to_string(step) + ": must be in (0, 0.1]");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (!GoodStep(steps[k])) {
      return Fail(error, "steps[" + std::to_string(k) + "] = " + std::to_string(steps[k]) +
                             ": must be in (0, 0.1]");
    }
  }
  return true;
}

bool GradientCheckOptions::IsValid(std::string* error) const {
  std::string why;
  if (!differences.IsValid(&why)) return Fail(error, "differences." + why);
  if (!(tolerance > 0.0)) return Fail(error, "tolerance: must be > 0");
  return true;
}

namespace internal {

DifferencePlan PlanDifferences(const DesignSpace& space, const DesignPoint& base,
                               const Eigen::VectorXd& u, const FiniteDifferenceOptions& options) {
  const int n = space.num_continuous();
  DESIGN_THROW_UNLESS(options.steps.empty() || static_cast<int>(options.steps.size()) == n,
                      "FiniteDifferenceOptions.steps: " + std::to_string(options.steps.size()) +
                          " steps for " + std::to_string(n) + " continuous parameters");
  DifferencePlan plan;
  plan.entries.resize(static_cast<std::size_t>(n));
  auto add = [&](int k, double uk) {
    Eigen::VectorXd v = u;
    v[k] = uk;
    DesignPoint p = base;
    // Only coordinate k moves: the others keep their exact physical values.
    p.continuous[k] = space.ToPhysical(v)[k];
    plan.points.push_back(std::move(p));
    return static_cast<int>(plan.points.size()) - 1;
  };
  for (int k = 0; k < n; ++k) {
    const double h =
        options.steps.empty() ? options.step : options.steps[static_cast<std::size_t>(k)];
    auto& entry = plan.entries[static_cast<std::size_t>(k)];
    const bool up = u[k] + h <= 1.0;
    const bool down = u[k] - h >= 0.0;
    if (options.scheme == DifferenceScheme::kCentral && up && down) {
      entry.plus = add(k, u[k] + h);
      entry.minus = add(k, u[k] - h);
      entry.du = 2.0 * h;
    } else if (up) {
      entry.plus = add(k, u[k] + h);
      entry.du = h;
    } else {
      entry.minus = add(k, u[k] - h);
      entry.du = h;
    }
  }
  return plan;
}

void AssembleDifferences(const Problem& problem, const DifferencePlan& plan, const Evaluation& base,
                         const std::vector<Evaluation>& evaluated, const Eigen::VectorXd& u,
                         Evaluation* out) {
  const Eigen::Index n = u.size();
  const Eigen::VectorXd dxdu = problem.space.PhysicalPerScaled(u);
  const std::size_t no = problem.objectives.size(), nc = problem.constraints.size();
  out->objective_gradients.assign(no, Eigen::VectorXd::Zero(n));
  out->constraint_gradients.assign(nc, Eigen::VectorXd::Zero(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& entry = plan.entries[static_cast<std::size_t>(k)];
    const Evaluation& plus =
        entry.plus < 0 ? base : evaluated[static_cast<std::size_t>(entry.plus)];
    const Evaluation& minus =
        entry.minus < 0 ? base : evaluated[static_cast<std::size_t>(entry.minus)];
    const double scale = 1.0 / (entry.du * dxdu[k]);  // ∂/∂x = (∂/∂u)/(dx/du)
    for (std::size_t i = 0; i < no; ++i) {
      out->objective_gradients[i][k] = (plus.objectives[i] - minus.objectives[i]) * scale;
    }
    for (std::size_t j = 0; j < nc; ++j) {
      out->constraint_gradients[j][k] = (plus.constraints[j] - minus.constraints[j]) * scale;
    }
  }
}

}  // namespace internal

Evaluation FiniteDifferenceGradients(const Problem& problem, Evaluator& evaluator,
                                     EvaluationStore* store, const DesignPoint& point,
                                     const FiniteDifferenceOptions& options) {
  std::string why;
  DESIGN_THROW_UNLESS(options.IsValid(&why), "FiniteDifferenceOptions." + why);
  DESIGN_THROW_UNLESS(point.continuous.size() == problem.space.num_continuous(),
                      "FiniteDifferenceGradients: point has the wrong size");
  const Eigen::VectorXd u = problem.space.ToScaled(point.continuous);
  Evaluation base = EvaluateThroughStore(problem, evaluator, store, point);
  const internal::DifferencePlan plan = internal::PlanDifferences(problem.space, point, u, options);
  std::vector<Evaluation> evaluated;
  evaluated.reserve(plan.points.size());
  for (const auto& p : plan.points) {
    evaluated.push_back(EvaluateThroughStore(problem, evaluator, store, p));
  }
  Evaluation out = base;
  internal::AssembleDifferences(problem, plan, base, evaluated, u, &out);
  return out;
}

GradientCheckResult CheckGradients(const Problem& problem, const DesignPoint& point,
                                   const GradientCheckOptions& options) {
  std::string why;
  DESIGN_THROW_UNLESS(problem.IsValid(&why), "Problem." + why);
  DESIGN_THROW_UNLESS(options.IsValid(&why), "GradientCheckOptions." + why);
  std::unique_ptr<Evaluator> evaluator = problem.make_evaluator();
  DESIGN_THROW_UNLESS(evaluator && evaluator->ProvidesGradients(),
                      "CheckGradients: the evaluator provides no gradients to check");
  const Evaluation analytic = EvaluateThroughStore(problem, *evaluator, nullptr, point);
  const Evaluation numeric =
      FiniteDifferenceGradients(problem, *evaluator, nullptr, point, options.differences);

  const Eigen::Index n = problem.space.num_continuous();
  const std::size_t no = problem.objectives.size(), nc = problem.constraints.size();
  GradientCheckResult result;
  result.analytic.resize(static_cast<Eigen::Index>(no + nc), n);
  result.finite_difference.resize(static_cast<Eigen::Index>(no + nc), n);
  const Eigen::VectorXd dxdu =
      problem.space.PhysicalPerScaled(problem.space.ToScaled(point.continuous));
  result.worst_error = 0.0;
  for (std::size_t q = 0; q < no + nc; ++q) {
    const bool is_objective = q < no;
    const Eigen::VectorXd& a =
        is_objective ? analytic.objective_gradients[q] : analytic.constraint_gradients[q - no];
    const Eigen::VectorXd& d =
        is_objective ? numeric.objective_gradients[q] : numeric.constraint_gradients[q - no];
    const double sigma =
        is_objective ? problem.objectives[q].scale : problem.constraints[q - no].scale;
    const std::string& name =
        is_objective ? problem.objectives[q].name : problem.constraints[q - no].name;
    result.analytic.row(static_cast<Eigen::Index>(q)) = a.transpose();
    result.finite_difference.row(static_cast<Eigen::Index>(q)) = d.transpose();
    for (Eigen::Index k = 0; k < n; ++k) {
      const double as = a[k] * dxdu[k] / sigma, ds = d[k] * dxdu[k] / sigma;
      double err = std::abs(as - ds) / std::max({1.0, std::abs(as), std::abs(ds)});
      if (std::isnan(err)) err = std::numeric_limits<double>::infinity();
      if (err > result.worst_error || result.worst_entry.empty()) {
        result.worst_error = err;
        result.worst_entry = std::string("d ") + (is_objective ? "objective" : "constraint") +
                             " '" + name + "' / d '" +
                             problem.space.continuous[static_cast<std::size_t>(k)].name + "'";
      }
    }
  }
  result.ok = result.worst_error <= options.tolerance;
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "gradient check %s: worst error %.3e at %s (tolerance %.1e)",
                result.ok ? "passed" : "FAILED", result.worst_error, result.worst_entry.c_str(),
                options.tolerance);
  result.message = buffer;
  return result;
}

}  // namespace design::optimize
