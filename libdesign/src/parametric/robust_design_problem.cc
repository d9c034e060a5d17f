#include "design/parametric/robust_design_problem.h"

#include <cmath>
#include <limits>
#include <memory>

#include "design/core/error.h"

namespace design::parametric {
void CheckRobustDesignProblem(const DesignProblem& problem, const EvaluatorRegistry& registry) {
  problem.Check(registry);
  const EvaluatorInfo& obj = registry.Get(problem.objective.evaluator);
  if (!obj.grid.available()) {
    throw InputError("objective " + obj.name +
                     ": the critical-set driver needs an evaluator that is a worst over the "
                     "uncertainty grid (worst_floquet_exponent_per_s)");
  }
  if (problem.objective.sense != optimize::Sense::kMinimize) {
    throw InputError("objective " + obj.name +
                     ": the critical-set driver minimises the grid's worst value (sense = "
                     "\"minimize\")");
  }
  for (const DesignVariable& v : problem.variables) {
    if (v.kind == VariableKind::kPlyCount) {
      throw InputError("variable " + v.name +
                       ": the critical-set driver takes continuous variables only (a ply count "
                       "is discrete; free ply_thickness instead)");
    }
  }
}

DesignGridProblem::DesignGridProblem(const DesignProblem& problem,
                                     const EvaluatorRegistry& registry,
                                     const RobustSolveOptions& options)
    : problem_(problem), registry_(registry), options_(options) {}

Design DesignGridProblem::DesignAt(const std::vector<double>& x) const {
  optimize::DesignPoint point;
  point.continuous =
      Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  return ApplyDesign(problem_.baseline, problem_.variables,
                     VariableValues(problem_.variables, point));
}

optimize::Problem DesignGridProblem::Problem(const std::vector<GridPoint>& critical,
                                             const std::vector<double>& start) const {
  optimize::Problem p = MakeCriticalSetProblem(problem_, registry_, critical);
  DESIGN_THROW_UNLESS(start.size() == p.space.continuous.size(),
                      "DesignGridProblem: the start has the wrong number of values");
  for (std::size_t k = 0; k < start.size(); ++k) p.space.continuous[k].initial = start[k];
  return p;
}

GridVerification DesignGridProblem::Verify(const std::vector<double>& x,
                                           const std::string& tag) const {
  GridVerification v;
  if (options_.load_verification && options_.load_verification(tag, &v)) return v;
  const EvaluatorInfo& obj = registry_.Get(problem_.objective.evaluator);
  const Design design = DesignAt(x);
  if (options_.evaluate_points && obj.grid.points) {
    v.points = obj.grid.points(design, problem_.settings);
    v.values = options_.evaluate_points(tag, v.points, [&](const GridPoint& p, GridWorkspace* ws) {
      return obj.grid.at_points(design, problem_.settings, {p}, ws).at(0);
    });
    v.complete = v.values.size() == v.points.size();
    // The worst as over_grid takes it: NaN (a failed point) is the worst, and stays.
    v.worst = -std::numeric_limits<double>::infinity();
    for (double g : v.values) {
      if (!std::isnan(v.worst) && !(g <= v.worst)) v.worst = g;
    }
  } else {
    v = obj.grid.over_grid(design, problem_.settings, options_.verification_parallelism);
  }
  if (v.complete && options_.save_verification) options_.save_verification(tag, v);
  return v;
}

RobustDesignSolution SolveRobustDesignProblem(const DesignProblem& problem,
                                              const EvaluatorRegistry& registry,
                                              const RobustSolveOptions& options) {
  CheckRobustDesignProblem(problem, registry);
  const optimize::DesignSpace space = MakeDesignSpace(problem.baseline, problem.variables);
  std::vector<double> start;
  bool start_is_baseline = true;
  for (std::size_t k = 0; k < space.continuous.size(); ++k) {
    start.push_back(space.continuous[k].initial);
    start_is_baseline =
        start_is_baseline && start.back() == BaselineValue(problem.baseline, problem.variables[k]);
  }
  const DesignGridProblem grid_problem(problem, registry, options);
  RobustDesignSolution s;
  s.robust = SolveRobustDesign(grid_problem, start, options.robust);
  s.best_values = s.robust.x;
  s.best = grid_problem.DesignAt(s.robust.x);

  // The objective from the verifications (a full grid each: not evaluated again), the terms and
  // constraints evaluated.
  std::vector<std::string> others = EvaluatorNames(problem);
  others.erase(others.begin());
  const EvaluatorInfo& obj = registry.Get(problem.objective.evaluator);
  const auto objective_of = [&](const GridVerification& v, const std::string& tag) {
    NamedValue n{obj.name, obj.unit, {}};
    if (v.complete) {
      n.value = {v.worst, !std::isnan(v.worst), "worst of the full-grid verification " + tag};
    } else {
      n.value.message = "verification " + tag + " incomplete";
    }
    return n;
  };
  const ActiveSetOptions& as = options.robust.active_set;
  if (start_is_baseline) {
    s.at_baseline.push_back(objective_of(s.robust.start, as.start_tag));
  } else {
    s.at_baseline = EvaluateAll(problem.baseline, {obj.name}, registry, problem.settings);
  }
  const std::vector<NamedValue> rest_base =
      EvaluateAll(problem.baseline, others, registry, problem.settings);
  s.at_baseline.insert(s.at_baseline.end(), rest_base.begin(), rest_base.end());
  if (const RobustRound* best = s.robust.best()) {
    s.at_best.push_back(
        objective_of(best->verification, as.round_tag + std::to_string(best->round)));
    const std::vector<NamedValue> rest = EvaluateAll(s.best, others, registry, problem.settings);
    s.at_best.insert(s.at_best.end(), rest.begin(), rest.end());
  }
  return s;
}

}  // namespace design::parametric
