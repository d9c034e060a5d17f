#include "design/parametric/pareto.h"

#include <cmath>

#include "design/core/error.h"

namespace design::parametric {

namespace {

// The value of evaluator `name` among `values` (NaN if it is not there or failed).
double ValueOf(const std::vector<NamedValue>& values, const std::string& name) {
  for (const NamedValue& v : values) {
    if (v.name == name) {
      return v.value.ok ? v.value.value : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// a is no worse than b in the sense `s`.
bool NoWorse(double a, double b, optimize::Sense s) {
  return s == optimize::Sense::kMinimize ? a <= b : a >= b;
}

}  // namespace

void MarkDominated(std::vector<ParetoPoint>* points, optimize::Sense objective_sense,
                   optimize::Sense second_sense) {
  auto usable = [](const ParetoPoint& p) {
    return p.feasible && std::isfinite(p.objective) && std::isfinite(p.second);
  };
  for (ParetoPoint& p : *points) {
    p.dominated = false;
    if (!usable(p)) continue;
    for (const ParetoPoint& q : *points) {
      if (&q == &p || !usable(q)) continue;
      const bool no_worse = NoWorse(q.objective, p.objective, objective_sense) &&
                            NoWorse(q.second, p.second, second_sense);
      const bool better = q.objective != p.objective || q.second != p.second;
      if (no_worse && better) {
        p.dominated = true;
        break;
      }
    }
  }
}

ParetoFront SolveParetoFront(const DesignProblem& problem, const EvaluatorRegistry& registry,
                             const ParetoOptions& pareto,
                             const optimize::OptimizeOptions& options) {
  registry.Get(pareto.second.evaluator);  // throws listing the known names
  DESIGN_THROW_UNLESS(!pareto.levels.empty(), "ParetoOptions.levels: give at least one level");
  for (double l : pareto.levels) {
    DESIGN_THROW_UNLESS(std::isfinite(l), "ParetoOptions.levels: every level must be finite");
  }
  DESIGN_THROW_UNLESS(std::isfinite(pareto.second.scale) && pareto.second.scale > 0,
                      "ParetoOptions.second.scale must be finite and > 0");
  DesignProblem p = problem;
  p.constraints.push_back({pareto.second.evaluator,
                           pareto.second.sense == optimize::Sense::kMinimize
                               ? optimize::Bound::kLessEqual
                               : optimize::Bound::kGreaterEqual,
                           pareto.levels.front(), pareto.second.scale});
  ParetoFront front;
  for (std::size_t i = 0; i < pareto.levels.size(); ++i) {
    p.constraints.back().bound = pareto.levels[i];
    if (pareto.warm_start && i > 0) {
      const ParetoPoint& previous = front.points.back();
      if (previous.feasible && previous.solution.best_values.size() == p.variables.size()) {
        for (std::size_t k = 0; k < p.variables.size(); ++k) {
          p.variables[k].initial = previous.solution.best_values[k];
        }
      }
    }
    optimize::OptimizeOptions o = options;
    if (pareto.history_path) o.history.path = pareto.history_path(i);
    ParetoPoint point;
    point.level = pareto.levels[i];
    point.solution = SolveDesignProblem(p, registry, o);
    const optimize::OptimizeResult& r = point.solution.result;
    front.evaluations += r.evaluations;
    front.replayed += r.replayed;
    if (r.status == optimize::Status::kCancelled || r.status == optimize::Status::kNotRun) {
      return front;  // incomplete: this level did not finish
    }
    point.feasible = r.feasible;
    point.objective = ValueOf(point.solution.at_best, problem.objective.evaluator);
    point.second = ValueOf(point.solution.at_best, pareto.second.evaluator);
    front.points.push_back(std::move(point));
    if (pareto.on_level) pareto.on_level(i, front.points.back().solution);
  }
  front.complete = true;
  MarkDominated(&front.points, problem.objective.sense, pareto.second.sense);
  return front;
}

}  // namespace design::parametric
