#include "design/optimize/problem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "internal.h"

namespace design::optimize {
namespace {

using internal::Fail;
using internal::FormatNumber;

using EvaluateFunction = std::function<void(const DesignPoint&, Evaluation*)>;

// Evaluators made by MakeEvaluatorFactory share the (stateless, thread-safe) function.
class FunctionEvaluator final : public Evaluator {
 public:
  FunctionEvaluator(std::shared_ptr<const EvaluateFunction> function, bool gradients)
      : function_(std::move(function)), gradients_(gradients) {}
  void Evaluate(const DesignPoint& point, Evaluation* out) override { (*function_)(point, out); }
  bool ProvidesGradients() const override { return gradients_; }

 private:
  std::shared_ptr<const EvaluateFunction> function_;
  bool gradients_;
};

}  // namespace

bool Objective::IsValid(std::string* error) const {
  if (name.empty()) return Fail(error, "name: must not be empty");
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    return Fail(error, "scale = " + FormatNumber(scale) + ": must be finite and > 0");
  }
  if (!(weight >= 0.0) || !std::isfinite(weight)) {
    return Fail(error, "weight = " + FormatNumber(weight) + ": must be finite and >= 0");
  }
  return true;
}

bool Constraint::IsValid(std::string* error) const {
  if (name.empty()) return Fail(error, "name: must not be empty");
  if (!std::isfinite(bound))
    return Fail(error, "bound = " + FormatNumber(bound) + ": must be finite");
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    return Fail(error, "scale = " + FormatNumber(scale) + ": must be finite and > 0");
  }
  return true;
}

bool Evaluation::IsFinite() const {
  for (double v : objectives) {
    if (!std::isfinite(v)) return false;
  }
  for (double v : constraints) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

EvaluatorFactory MakeEvaluatorFactory(EvaluateFunction evaluate, bool provides_gradients) {
  auto shared = std::make_shared<const EvaluateFunction>(std::move(evaluate));
  return [shared, provides_gradients]() -> std::unique_ptr<Evaluator> {
    return std::make_unique<FunctionEvaluator>(shared, provides_gradients);
  };
}

bool Problem::IsValid(std::string* error) const {
  std::string why;
  if (!space.IsValid(&why)) return Fail(error, "space." + why);
  if (objectives.empty()) return Fail(error, "objectives: at least one is needed");
  std::set<std::string> names;
  double total_weight = 0.0;
  for (std::size_t i = 0; i < objectives.size(); ++i) {
    const std::string where = "objectives[" + std::to_string(i) + "] (" + objectives[i].name + ")";
    if (!objectives[i].IsValid(&why)) return Fail(error, where + ": " + why);
    if (!names.insert(objectives[i].name).second) return Fail(error, where + ": name: duplicate");
    total_weight += objectives[i].weight;
  }
  if (!(total_weight > 0.0)) return Fail(error, "objectives: every weight is 0");
  for (std::size_t j = 0; j < constraints.size(); ++j) {
    const std::string where =
        "constraints[" + std::to_string(j) + "] (" + constraints[j].name + ")";
    if (!constraints[j].IsValid(&why)) return Fail(error, where + ": " + why);
    if (!names.insert(constraints[j].name).second) {
      return Fail(error, where + ": name: duplicate");
    }
  }
  if (!make_evaluator) return Fail(error, "make_evaluator: must be set");
  return true;
}

double Problem::ScalarObjective(const Evaluation& evaluation) const {
  double f = 0.0;
  for (std::size_t i = 0; i < objectives.size(); ++i) {
    const Objective& o = objectives[i];
    if (o.weight == 0.0) continue;
    const double sign = o.sense == Sense::kMinimize ? 1.0 : -1.0;
    f += o.weight * sign * evaluation.objectives[i] / o.scale;
  }
  return f;
}

Eigen::VectorXd Problem::NormalisedConstraints(const Evaluation& evaluation) const {
  Eigen::VectorXd c(static_cast<Eigen::Index>(constraints.size()));
  for (std::size_t j = 0; j < constraints.size(); ++j) {
    const Constraint& k = constraints[j];
    const double g = evaluation.constraints[j];
    c[static_cast<Eigen::Index>(j)] =
        (k.type == Bound::kLessEqual ? g - k.bound : k.bound - g) / k.scale;
  }
  return c;
}

double Problem::MaxViolation(const Evaluation& evaluation) const {
  const Eigen::VectorXd c = NormalisedConstraints(evaluation);
  double v = 0.0;
  for (Eigen::Index j = 0; j < c.size(); ++j) {
    if (std::isnan(c[j])) return std::numeric_limits<double>::quiet_NaN();
    v = std::max(v, c[j]);
  }
  return v;
}

}  // namespace design::optimize
