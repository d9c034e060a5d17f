#include "design/parametric/pareto.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"
#include "design/parallel/executor.h"

namespace design::parametric {

namespace {

// a is no worse than b in the sense `s`.
bool NoWorse(double a, double b, optimize::Sense s) {
  return s == optimize::Sense::kMinimize ? a <= b : a >= b;
}

// The problem with the ε constraint at `level` appended.
DesignProblem AtLevel(const DesignProblem& problem, const ParetoOptions& pareto, double level) {
  DesignProblem p = problem;
  p.constraints.push_back({pareto.second.evaluator,
                           pareto.second.sense == optimize::Sense::kMinimize
                               ? optimize::Bound::kLessEqual
                               : optimize::Bound::kGreaterEqual,
                           level, pareto.second.scale});
  return p;
}

}  // namespace

std::vector<VerifiedValue> VerifyDesign(const Design& design, const DesignProblem& problem,
                                        const std::vector<NamedValue>& at_design,
                                        const ParetoVerification& verify,
                                        const EvaluatorRegistry& registry, double tolerance,
                                        bool* all_met) {
  const std::vector<NamedValue> values =
      EvaluateAll(design, verify.evaluators, registry, verify.settings);
  std::vector<VerifiedValue> out;
  bool ok = true;
  for (const NamedValue& v : values) {
    VerifiedValue r;
    r.value = v;
    r.front = ValueOf(at_design, v.name);
    r.met = v.value.ok && std::isfinite(v.value.value);
    for (const DesignConstraint& c : problem.constraints) {
      if (c.evaluator != v.name) continue;
      // The tightest bound of this evaluator's side (a problem may bound it twice).
      const double violation = NormalisedViolation(c, v.value.value);
      if (!r.bounded || violation > 0) r.bound = c.bound;
      r.bounded = true;
      r.met = r.met && violation <= tolerance;
    }
    ok = ok && r.met;
    out.push_back(std::move(r));
  }
  if (all_met != nullptr) *all_met = ok && !out.empty();
  return out;
}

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
  if (pareto.verify) {
    DESIGN_THROW_UNLESS(!pareto.verify->evaluators.empty(),
                        "ParetoOptions.verify: name at least one evaluator");
    for (const std::string& n : pareto.verify->evaluators) registry.Get(n);
    std::string error;
    DESIGN_THROW_UNLESS(pareto.verify->settings.IsValid(&error),
                        "ParetoOptions.verify.settings: " + error);
  }
  std::vector<Design> reference_designs;
  for (const ParetoReference& r : pareto.references) {
    DESIGN_THROW_UNLESS(r.values.size() == problem.variables.size(),
                        "ParetoOptions.references (" + r.label +
                            "): give one value per variable (" +
                            std::to_string(problem.variables.size()) + ")");
    reference_designs.push_back(ApplyDesign(problem.baseline, problem.variables, r.values));
  }
  DesignProblem p = AtLevel(problem, pareto, pareto.levels.front());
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
  // The references, then the verification of every point and reference: one design per task,
  // on the options' threads (each task's evaluators run in order, so the values do not depend
  // on the thread count).
  const std::vector<std::string> names = EvaluatorNames(problem);
  for (std::size_t r = 0; r < pareto.references.size(); ++r) {
    ParetoReferencePoint q;
    q.reference = pareto.references[r];
    q.design = reference_designs[r];
    front.references.push_back(std::move(q));
  }
  std::vector<std::string> reference_names = names;
  if (std::find(names.begin(), names.end(), pareto.second.evaluator) == names.end()) {
    reference_names.push_back(pareto.second.evaluator);
  }
  const std::size_t n_points = pareto.verify ? front.points.size() : 0;
  const std::size_t n_tasks = n_points + front.references.size();
  const double tolerance = options.driver.constraint_tolerance;
  const parallel::ParallelForSummary done = parallel::ParallelForIndex(
      options.parallelism, n_tasks,
      [&](std::size_t k, int) {
        if (k < n_points) {
          ParetoPoint& q = front.points[k];
          q.verification =
              VerifyDesign(q.solution.best, AtLevel(problem, pareto, q.level), q.solution.at_best,
                           *pareto.verify, registry, tolerance, &q.verified);
          return;
        }
        ParetoReferencePoint& q = front.references[k - n_points];
        q.values = EvaluateAll(q.design, reference_names, registry, problem.settings);
        q.objective = ValueOf(q.values, problem.objective.evaluator);
        q.second = ValueOf(q.values, pareto.second.evaluator);
        if (pareto.verify) {
          // Against the problem's own constraints (a reference sits at no level).
          q.verification = VerifyDesign(q.design, problem, q.values, *pareto.verify, registry,
                                        tolerance, &q.verified);
        }
      },
      options.cancel);
  if (done.cancelled) front.complete = false;  // the verification did not finish
  return front;
}

}  // namespace design::parametric
