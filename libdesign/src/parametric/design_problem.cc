#include "design/parametric/design_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "design/core/error.h"

namespace design::parametric {

std::vector<std::string> EvaluatorNames(const DesignProblem& p) {
  std::vector<std::string> names = {p.objective.evaluator};
  for (const DesignObjectiveTerm& t : p.objective_terms) names.push_back(t.evaluator);
  for (const DesignConstraint& c : p.constraints) names.push_back(c.evaluator);
  return names;
}

void DesignProblem::Check(const EvaluatorRegistry& registry) const {
  if (variables.empty()) throw InputError("a design problem needs at least one variable");
  (void)registry.Get(objective.evaluator);
  if (!(std::isfinite(objective.scale) && objective.scale > 0)) {
    throw InputError("objective " + objective.evaluator + ": scale must be finite and > 0");
  }
  for (std::size_t j = 0; j < objective_terms.size(); ++j) {
    const DesignObjectiveTerm& t = objective_terms[j];
    (void)registry.Get(t.evaluator);
    const std::string where = "objective term " + std::to_string(j) + " " + t.evaluator;
    if (!(std::isfinite(t.scale) && t.scale > 0)) {
      throw InputError(where + ": scale must be finite and > 0");
    }
    if (!(std::isfinite(t.weight) && t.weight >= 0)) {
      throw InputError(where + ": weight must be finite and >= 0");
    }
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

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The values of the structural variables (IsStructural) among `values`: the key under which a
/// thread's GridWorkspace keeps its models.
std::vector<double> StructureKey(const std::vector<DesignVariable>& variables,
                                 const std::vector<double>& values) {
  std::vector<double> key;
  for (std::size_t k = 0; k < variables.size(); ++k) {
    if (IsStructural(variables[k].kind)) key.push_back(values[k]);
  }
  return key;
}

/// One optimiser thread's evaluator: applies the point to the baseline and runs the named
/// evaluators with the thread's workspace (a structure's models are built once while only
/// controller variables move). With a critical set, the objective is the max of its grid form
/// over the set (NaN if any point fails).
class DesignEvaluator final : public optimize::Evaluator {
 public:
  DesignEvaluator(const DesignProblem& problem, std::vector<const EvaluatorInfo*> functions,
                  std::size_t num_objectives, const std::vector<GridPoint>* critical)
      : problem_(problem),
        functions_(std::move(functions)),
        num_objectives_(num_objectives),
        critical_(critical),
        refuse_placement_(problem.refuse_misplaced_ambs &&
                          std::any_of(problem.variables.begin(), problem.variables.end(),
                                      [](const DesignVariable& v) {
                                        return v.kind == VariableKind::kAmbPosition;
                                      })) {}

  void Evaluate(const optimize::DesignPoint& point, optimize::Evaluation* out) override {
    out->objectives.assign(num_objectives_, kNaN);
    out->constraints.assign(functions_.size() - num_objectives_, kNaN);
    const std::vector<double> values = VariableValues(problem_.variables, point);
    // refuse_misplaced_ambs: the clearance of the point's AMB positions on the baseline's
    // structure, known before any model is built.
    const double clearance = refuse_placement_ ? ClearanceOf(values) : 0.0;
    const auto only_clearance = [&] {
      for (std::size_t k = 0; k < functions_.size(); ++k) {
        if (functions_[k]->name != "amb_placement_clearance_m") continue;
        (k < num_objectives_ ? out->objectives[k] : out->constraints[k - num_objectives_]) =
            clearance;
      }
    };
    if (refuse_placement_ && clearance < 0) {
      only_clearance();  // too close to a joint or another AMB: not a design to build
      return;
    }
    Design d;
    try {
      d = ApplyDesign(problem_.baseline, problem_.variables, values);
    } catch (const InputError&) {
      // Not a valid driveline (e.g. a wall thicker than the radius, an AMB off its segment):
      // NaN, but with refuse_misplaced_ambs the clearance that tells the driver the way back.
      if (refuse_placement_) only_clearance();
      return;
    }
    workspace_.structure = StructureKey(problem_.variables, values);
    workspace_.design = values;
    for (std::size_t k = 0; k < functions_.size(); ++k) {
      double v = kNaN;
      try {
        if (k == 0 && critical_ != nullptr) {
          v = -std::numeric_limits<double>::infinity();
          for (double g :
               functions_[0]->grid.at_points(d, problem_.settings, *critical_, &workspace_)) {
            if (std::isnan(g)) {
              v = kNaN;  // a failed point is the worst of all
              break;
            }
            v = std::max(v, g);
          }
        } else {
          const EvaluatorValue r = functions_[k]->Evaluate(d, problem_.settings, &workspace_);
          if (r.ok) v = r.value;
        }
      } catch (const InputError&) {
        v = kNaN;  // e.g. an AMB that cannot levitate: the design has no value here
      }
      (k < num_objectives_ ? out->objectives[k] : out->constraints[k - num_objectives_]) = v;
    }
  }

 private:
  // AmbPlacementClearance of the baseline's AMBs with the AMB-position variables at `values`.
  double ClearanceOf(const std::vector<double>& values) const {
    const Driveline& base = problem_.baseline.driveline;
    std::vector<robust::AmbSite> ambs = base.ambs;
    for (std::size_t k = 0; k < problem_.variables.size(); ++k) {
      const DesignVariable& v = problem_.variables[k];
      if (v.kind != VariableKind::kAmbPosition) continue;
      const int a = base.AmbIndex(v.target);
      if (a >= 0) ambs[static_cast<std::size_t>(a)].at.x_m = values[k];
    }
    return AmbPlacementClearance(base.structure, ambs, problem_.settings.placement);
  }

  const DesignProblem& problem_;
  const std::vector<const EvaluatorInfo*> functions_;
  const std::size_t num_objectives_;
  const std::vector<GridPoint>* critical_;
  const bool refuse_placement_;  // refuse_misplaced_ambs with AMB-position variables
  GridWorkspace workspace_;
};

optimize::Problem BuildProblem(const DesignProblem& problem, const EvaluatorRegistry& registry,
                               const std::vector<GridPoint>* critical) {
  optimize::Problem p;
  p.space = MakeDesignSpace(problem.baseline, problem.variables);
  const EvaluatorInfo& obj = registry.Get(problem.objective.evaluator);
  p.objectives.push_back(
      {obj.name, obj.unit, problem.objective.sense, problem.objective.scale, 1.0});
  std::vector<const EvaluatorInfo*> functions = {&obj};
  // Names are unique in an optimize::Problem: a term is "term_<evaluator>", an evaluator that
  // bounds a design twice (a min and a max) gets "_2" on its second constraint.
  std::vector<std::string> used = {obj.name};
  const auto unique = [&used](std::string name) {
    const std::string stem = name;
    for (int k = 2; std::find(used.begin(), used.end(), name) != used.end(); ++k) {
      name = stem + "_" + std::to_string(k);
    }
    used.push_back(name);
    return name;
  };
  for (const DesignObjectiveTerm& t : problem.objective_terms) {
    const EvaluatorInfo& e = registry.Get(t.evaluator);
    p.objectives.push_back({unique("term_" + e.name), e.unit, t.sense, t.scale, t.weight});
    functions.push_back(&e);
  }
  for (const DesignConstraint& c : problem.constraints) {
    const EvaluatorInfo& e = registry.Get(c.evaluator);
    p.constraints.push_back({unique(e.name), e.unit, c.type, c.bound, c.scale});
    functions.push_back(&e);
  }
  const DesignProblem* dp = &problem;
  const std::size_t num_objectives = p.objectives.size();
  p.make_evaluator = [dp, functions, num_objectives,
                      critical]() -> std::unique_ptr<optimize::Evaluator> {
    return std::make_unique<DesignEvaluator>(*dp, functions, num_objectives, critical);
  };
  return p;
}

}  // namespace

optimize::Problem MakeProblem(const DesignProblem& problem, const EvaluatorRegistry& registry) {
  problem.Check(registry);
  return BuildProblem(problem, registry, nullptr);
}

optimize::Problem MakeCriticalSetProblem(const DesignProblem& problem,
                                         const EvaluatorRegistry& registry,
                                         const std::vector<GridPoint>& critical) {
  problem.Check(registry);
  DESIGN_THROW_UNLESS(registry.Get(problem.objective.evaluator).grid.available(),
                      "MakeCriticalSetProblem: the objective has no grid form");
  return BuildProblem(problem, registry, &critical);
}

double ValueOf(const std::vector<NamedValue>& values, const std::string& name) {
  for (const NamedValue& v : values) {
    if (v.name == name) return v.value.ok ? v.value.value : kNaN;
  }
  return kNaN;
}

double NormalisedViolation(const DesignConstraint& c, double value) {
  return c.type == optimize::Bound::kLessEqual ? (value - c.bound) / c.scale
                                               : (c.bound - value) / c.scale;
}

std::vector<NamedValue> EvaluateAll(const Design& design, const std::vector<std::string>& names,
                                    const EvaluatorRegistry& registry,
                                    const EvaluatorSettings& settings) {
  std::vector<NamedValue> out;
  // One design: evaluators sharing a box (S and the worst exponent, the avc_* family) or a
  // synthesis (hinf_*, savc_*) compute it once, as inside the optimiser.
  GridWorkspace workspace;
  workspace.design = {0.0};
  for (const std::string& n : names) {
    const EvaluatorInfo& e = registry.Get(n);
    NamedValue v{e.name, e.unit, {}};
    try {
      v.value = e.Evaluate(design, settings, &workspace);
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
