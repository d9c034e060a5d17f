#include "design/parametric/design_problem.h"

#include <cmath>

#include "design/core/error.h"

namespace design::parametric {
namespace {

std::vector<std::string> EvaluatorNames(const DesignProblem& p) {
  std::vector<std::string> names = {p.objective.evaluator};
  for (const DesignConstraint& c : p.constraints) names.push_back(c.evaluator);
  return names;
}

}  // namespace

void DesignProblem::Check(const EvaluatorRegistry& registry) const {
  if (variables.empty()) throw InputError("a design problem needs at least one variable");
  (void)registry.Get(objective.evaluator);
  if (!(std::isfinite(objective.scale) && objective.scale > 0)) {
    throw InputError("objective " + objective.evaluator + ": scale must be finite and > 0");
  }
  for (std::size_t j = 0; j < constraints.size(); ++j) {
    const DesignConstraint& c = constraints[j];
    (void)registry.Get(c.evaluator);
    if (!std::isfinite(c.bound)) {
      throw InputError("constraints[" + std::to_string(j) + "] " + c.evaluator +
                       ": bound must be finite");
    }
    if (!(std::isfinite(c.scale) && c.scale > 0)) {
      throw InputError("constraints[" + std::to_string(j) + "] " + c.evaluator +
                       ": scale must be finite and > 0");
    }
  }
  std::string why;
  if (!settings.IsValid(&why)) throw InputError("settings: " + why);
  CheckVariables(baseline, variables, settings.placement);
}

optimize::Problem MakeProblem(const DesignProblem& problem, const EvaluatorRegistry& registry) {
  problem.Check(registry);
  optimize::Problem p;
  p.space = MakeDesignSpace(problem.baseline, problem.variables);
  const EvaluatorInfo& obj = registry.Get(problem.objective.evaluator);
  p.objectives.push_back(
      {obj.name, obj.unit, problem.objective.sense, problem.objective.scale, 1.0});
  std::vector<const EvaluatorInfo*> functions = {&obj};
  for (const DesignConstraint& c : problem.constraints) {
    const EvaluatorInfo& e = registry.Get(c.evaluator);
    p.constraints.push_back({e.name, e.unit, c.type, c.bound, c.scale});
    functions.push_back(&e);
  }
  const DesignProblem* dp = &problem;
  p.make_evaluator = optimize::MakeEvaluatorFactory(
      [dp, functions](const optimize::DesignPoint& point, optimize::Evaluation* out) {
        out->objectives.assign(1, std::numeric_limits<double>::quiet_NaN());
        out->constraints.assign(functions.size() - 1, std::numeric_limits<double>::quiet_NaN());
        Design d;
        try {
          d = ApplyDesign(dp->baseline, dp->variables, VariableValues(dp->variables, point));
        } catch (const InputError&) {
          return;  // not a valid driveline (e.g. a wall thicker than the radius): NaN
        }
        for (std::size_t k = 0; k < functions.size(); ++k) {
          double v = std::numeric_limits<double>::quiet_NaN();
          try {
            const EvaluatorValue r = functions[k]->evaluate(d, dp->settings);
            if (r.ok) v = r.value;
          } catch (const InputError&) {
            // e.g. an AMB that cannot levitate: the design has no value here.
          }
          (k == 0 ? out->objectives[0] : out->constraints[k - 1]) = v;
        }
      });
  return p;
}

std::vector<NamedValue> EvaluateAll(const Design& design, const std::vector<std::string>& names,
                                    const EvaluatorRegistry& registry,
                                    const EvaluatorSettings& settings) {
  std::vector<NamedValue> out;
  for (const std::string& n : names) {
    const EvaluatorInfo& e = registry.Get(n);
    NamedValue v{e.name, e.unit, {}};
    try {
      v.value = e.evaluate(design, settings);
    } catch (const InputError& ex) {
      v.value.message = ex.what();
    }
    out.push_back(std::move(v));
  }
  return out;
}

DesignSolution SolveDesignProblem(const DesignProblem& problem, const EvaluatorRegistry& registry,
                                  const optimize::OptimizeOptions& options) {
  const optimize::Problem p = MakeProblem(problem, registry);
  DesignSolution s;
  s.result = optimize::Optimize(p, options);
  s.best = problem.baseline;
  if (s.result.best.continuous.size() + static_cast<Eigen::Index>(s.result.best.discrete.size()) ==
          static_cast<Eigen::Index>(problem.variables.size()) &&
      !s.result.best_evaluation.objectives.empty()) {
    s.best_values = VariableValues(problem.variables, s.result.best);
    s.best = ApplyDesign(problem.baseline, problem.variables, s.best_values);
  }
  const std::vector<std::string> names = EvaluatorNames(problem);
  s.at_baseline = EvaluateAll(problem.baseline, names, registry, problem.settings);
  s.at_best = EvaluateAll(s.best, names, registry, problem.settings);
  return s;
}

}  // namespace design::parametric
