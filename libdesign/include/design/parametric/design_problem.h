#pragma once
// A design problem over a parametric driveline: variables (design_variables.h), an objective and
// constraints named by evaluator (evaluators.h), and the settings that carry the uncertainty
// grid's axes. MakeProblem turns it into an optimize::Problem that the NLopt/Ipopt drivers and
// the parallel multistart solve; every evaluation applies the design point to the baseline and
// runs the named evaluators (one Design per point, evaluators share nothing mutable, so any
// thread count gives the same result).
//
//   DesignProblem p;
//   p.baseline = ...;                              // from a driveline file or the API
//   p.variables = {{"theta", VariableKind::kPlyAngle, "FMC", {0, 1}, 0.17, 1.4}};
//   p.objective = {"shaft_mass_kg", optimize::Sense::kMinimize, 1.0};
//   p.constraints = {{"torsional_buckling_safety_factor", optimize::Bound::kGreaterEqual, 2.0}};
//   const DesignSolution s = SolveDesignProblem(p, BuiltinEvaluators(), options);

#include <string>
#include <vector>

#include "design/optimize/optimize.h"
#include "design/parametric/design_variables.h"
#include "design/parametric/evaluators.h"

namespace design::parametric {

/// The objective: an evaluator to minimise or maximise.
struct DesignObjective {
  std::string evaluator;  ///< a registered name
  optimize::Sense sense{optimize::Sense::kMinimize};
  double scale{1.0};  ///< typical magnitude in the evaluator's unit, > 0
};

/// A further term of the scalar objective, F += weight × value / scale (e.g. a small tie-break
/// where the main objective has a plateau the variables cannot leave).
struct DesignObjectiveTerm {
  std::string evaluator;  ///< a registered name
  optimize::Sense sense{optimize::Sense::kMinimize};
  double scale{1.0};   ///< typical magnitude in the evaluator's unit, > 0
  double weight{0.0};  ///< ≥ 0, finite
};

/// A constraint: an evaluator on one side of a bound.
struct DesignConstraint {
  std::string evaluator;  ///< a registered name
  optimize::Bound type{optimize::Bound::kGreaterEqual};
  double bound{0.0};  ///< in the evaluator's unit
  double scale{1.0};  ///< typical magnitude of g − bound, > 0
};

/// The problem.
struct DesignProblem {
  Design baseline{};                        ///< everything the variables do not free
  std::vector<DesignVariable> variables{};  ///< at least one
  DesignObjective objective{};
  std::vector<DesignObjectiveTerm> objective_terms{};  ///< added to the objective's F
  std::vector<DesignConstraint> constraints{};
  EvaluatorSettings settings{};  ///< shared by every evaluator (grid axes, torque, limits)
  /// With AMB-position variables: a design whose AMB placement clearance (AmbPlacementClearance
  /// under settings.placement) is negative is not built — every evaluator but
  /// amb_placement_clearance_m gives NaN there, which the drivers' NaN policy moves away from
  /// (the rule of the PID study, whose placements too close to a joint are not designs). False:
  /// every evaluator judges it.
  bool refuse_misplaced_ambs{false};

  /// Checks names against `registry`, scales, settings and the variables (CheckVariables).
  /// Throws design::InputError naming the bad entry.
  void Check(const EvaluatorRegistry& registry) const;
};

/// The evaluators a problem names: the objective, its further terms, then the constraints.
std::vector<std::string> EvaluatorNames(const DesignProblem& problem);

/// The optimize::Problem of `problem` (objective, its terms, then constraints). `problem` and
/// `registry` must outlive it. An evaluator that fails gives NaN (the drivers report it).
optimize::Problem MakeProblem(const DesignProblem& problem, const EvaluatorRegistry& registry);

/// The same with the objective taken as the max of its grid form (EvaluatorInfo::grid) over
/// `critical`, for the critical-set driver (robust_design_problem.h). `critical` must outlive
/// the problem. Throws InputError if the objective has no grid form.
optimize::Problem MakeCriticalSetProblem(const DesignProblem& problem,
                                         const EvaluatorRegistry& registry,
                                         const std::vector<GridPoint>& critical);

/// One evaluator's value at a design, for reports.
struct NamedValue {
  std::string name;
  std::string unit;
  EvaluatorValue value;
};

/// The value of evaluator `name` in `values`; NaN where it failed or is absent.
double ValueOf(const std::vector<NamedValue>& values, const std::string& name);

/// How far `value` violates constraint `c`, normalised as the drivers see it: (g − b)/σ for
/// g ≤ b, (b − g)/σ for g ≥ b (> 0: violated; NaN for a NaN value).
double NormalisedViolation(const DesignConstraint& c, double value);

/// Every evaluator of `names` at `design` (failures are kept with their message; an exception
/// of an evaluator becomes a failed value).
std::vector<NamedValue> EvaluateAll(const Design& design, const std::vector<std::string>& names,
                                    const EvaluatorRegistry& registry,
                                    const EvaluatorSettings& settings);

/// What SolveDesignProblem found.
struct DesignSolution {
  optimize::OptimizeResult result;      ///< status, best point, starts, constraint reports
  std::vector<double> best_values;      ///< per variable, SI (empty if nothing was evaluated)
  Design best;                          ///< the best design (the baseline if nothing was)
  std::vector<NamedValue> at_baseline;  ///< objective and constraint evaluators at the baseline
  std::vector<NamedValue> at_best;      ///< the same at the best design
};

/// Checks the problem, optimises it with `options` and evaluates the objective and every
/// constraint at the baseline and at the best design. Never throws on non-convergence (see
/// result.status); throws InputError on invalid input.
DesignSolution SolveDesignProblem(const DesignProblem& problem, const EvaluatorRegistry& registry,
                                  const optimize::OptimizeOptions& options);

}  // namespace design::parametric
