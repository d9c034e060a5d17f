#include <cmath>
#include <limits>

#include "design/core/error.h"
#include "internal.h"

namespace design::optimize::internal {

StartEvaluator::StartEvaluator(const Problem& problem, const OptimizeOptions& options,
                               std::vector<double> discrete, Evaluator& evaluator,
                               EvaluationStore* store, PointsEvaluator points_evaluator,
                               std::atomic<bool>* stop_run, NewEvaluation on_new)
    : problem_(problem),
      options_(options),
      discrete_(std::move(discrete)),
      evaluator_(evaluator),
      store_(store),
      points_evaluator_(std::move(points_evaluator)),
      stop_run_(stop_run),
      on_new_(std::move(on_new)) {}

void StartEvaluator::RequestStop(StopReason reason, const std::string& message) {
  if (stop_reason_ != StopReason::kNone) return;  // the first reason is the one reported
  stop_reason_ = reason;
  stop_message_ = message;
}

void StartEvaluator::Capture() {
  try {
    throw;
  } catch (const Cancelled& e) {
    RequestStop(StopReason::kCancelled, e.what());
    stop_run_->store(true);  // a cancellation stops every start, not just this one
  } catch (const std::exception& e) {
    RequestStop(StopReason::kEvaluationError, e.what());
  } catch (...) {
    RequestStop(StopReason::kEvaluationError, "unknown exception from the evaluator");
  }
}

bool StartEvaluator::EvaluateAt(const Eigen::VectorXd& u, DesignPoint* point, Evaluation* e) {
  if (must_stop()) return false;
  if ((options_.cancel && options_.cancel->load()) || stop_run_->load()) {
    RequestStop(StopReason::kCancelled, "run cancelled");
    stop_run_->store(true);
    return false;
  }
  point->continuous = problem_.space.ToPhysical(u);
  point->discrete = discrete_;
  ++requests_;
  try {
    bool cached = false;
    double seconds = 0.0;
    *e = EvaluateThroughStore(problem_, evaluator_, store_, *point, &cached, &seconds);
    if (!cached) {
      ++evaluations_;
      if (on_new_) on_new_(*point, *e, seconds);
    }
  } catch (...) {
    Capture();
    return false;
  }
  if (!e->IsFinite()) ++nan_evaluations_;
  return true;
}

void StartEvaluator::Consider(const DesignPoint& point, const Evaluation& e) {
  if (!e.IsFinite()) return;
  const double f = problem_.ScalarObjective(e);
  const double violation = problem_.MaxViolation(e);
  const double tol = options_.driver.constraint_tolerance;
  const bool feasible = violation <= tol;
  const bool best_feasible = have_best_ && best_violation_ <= tol;
  bool better = !have_best_;
  if (have_best_) {
    if (feasible) {
      better = !best_feasible || f < best_f_;
    } else {
      better = !best_feasible && violation < best_violation_;
    }
  }
  if (!better) return;
  have_best_ = true;
  best_ = point;
  best_evaluation_ = e;
  best_f_ = f;
  best_violation_ = violation;
}

bool StartEvaluator::Values(const double* u, double* f, Eigen::VectorXd* c) {
  if (must_stop()) return false;
  if (solver_requests_ >= options_.driver.max_evaluations) {
    RequestStop(
        StopReason::kBudget,
        "evaluation budget of " + std::to_string(options_.driver.max_evaluations) + " used up");
    return false;
  }
  ++solver_requests_;
  const Eigen::Map<const Eigen::VectorXd> uv(u, problem_.space.num_continuous());
  DesignPoint point;
  Evaluation e;
  if (!EvaluateAt(uv, &point, &e)) return false;
  *f = problem_.ScalarObjective(e);
  *c = problem_.NormalisedConstraints(e);
  if (!e.IsFinite()) return false;
  Consider(point, e);
  return true;
}

bool StartEvaluator::Gradients(const double* u, Eigen::VectorXd* df, Eigen::MatrixXd* dc) {
  const Eigen::Index n = problem_.space.num_continuous();
  const Eigen::VectorXd uv = Eigen::Map<const Eigen::VectorXd>(u, n);
  DesignPoint point;
  Evaluation e;
  if (!EvaluateAt(uv, &point, &e)) return false;
  if (!e.IsFinite()) return false;
  Consider(point, e);  // the solver may ask for a gradient before the value (Ipopt does)
  if (!evaluator_.ProvidesGradients()) {
    const DifferencePlan plan =
        PlanDifferences(problem_.space, point, uv, options_.driver.differences);
    std::vector<Evaluation> evaluated;
    try {
      int calls = 0;
      evaluated = points_evaluator_(plan.points, &calls);
      evaluations_ += calls;
      requests_ += static_cast<int>(plan.points.size());
    } catch (...) {
      Capture();
      return false;
    }
    for (const auto& p : evaluated) {
      if (!p.IsFinite()) ++nan_evaluations_;
    }
    AssembleDifferences(problem_, plan, e, evaluated, uv, &e);
  }
  const Eigen::VectorXd dxdu = problem_.space.PhysicalPerScaled(uv);
  df->setZero(n);
  for (std::size_t i = 0; i < problem_.objectives.size(); ++i) {
    const Objective& o = problem_.objectives[i];
    if (o.weight == 0.0) continue;
    const double sign = o.sense == Sense::kMinimize ? 1.0 : -1.0;
    *df += (o.weight * sign / o.scale) * e.objective_gradients[i].cwiseProduct(dxdu);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(problem_.constraints.size());
  dc->setZero(m, n);
  for (Eigen::Index j = 0; j < m; ++j) {
    const Constraint& k = problem_.constraints[static_cast<std::size_t>(j)];
    const double sign = k.type == Bound::kLessEqual ? 1.0 : -1.0;
    dc->row(j) = (sign / k.scale) *
                 e.constraint_gradients[static_cast<std::size_t>(j)].cwiseProduct(dxdu).transpose();
  }
  return df->allFinite() && dc->allFinite();
}

void StartEvaluator::Report(StartResult* result) const {
  result->requests = requests_;
  result->evaluations = evaluations_;
  result->nan_evaluations = nan_evaluations_;
  if (have_best_) {
    result->best = best_;
    result->best_evaluation = best_evaluation_;
    result->best_objective = best_f_;
    result->best_violation = best_violation_;
    result->feasible = best_violation_ <= options_.driver.constraint_tolerance;
  } else {
    result->best.continuous = result->start_point;
    result->best.discrete = discrete_;
    result->best_objective = std::numeric_limits<double>::quiet_NaN();
    result->best_violation = std::numeric_limits<double>::quiet_NaN();
    result->feasible = false;
  }
}

}  // namespace design::optimize::internal
