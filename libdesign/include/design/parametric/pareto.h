#pragma once
// Pareto fronts of a design problem by the ε-constraint method: the problem's objective f1 is
// optimised once per level ε of a second criterion f2, with f2 ≤ ε (f2 minimised) or f2 ≥ ε
// (maximised) as one more constraint, each level on the problem's driver and multistart. Each
// level may start from the previous level's best design (warm start), and each keeps its own
// optimiser history, so a killed front resumes level by level. The front's points are the
// levels' best designs with both criteria evaluated there; a point another feasible point
// dominates (a local optimum of its level) is marked, not dropped.
//
//   ParetoOptions po;
//   po.second = {"first_bending_frequency_Hz", optimize::Sense::kMaximize, 10.0};
//   po.levels = {30, 40, 50};                       // Hz: f1 >= 30, >= 40, >= 50
//   const ParetoFront f = SolveParetoFront(problem, BuiltinEvaluators(), po, options);
//
// Each point may be verified (ParetoOptions::verify): evaluators evaluated again at the point's
// design under their own settings (a finer grid, another Floquet integrator, a tighter
// truncation), every bound of the level's problem on them checked, the values recorded.

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "design/parametric/design_problem.h"

namespace design::parametric {

/// An independent check of every point of a front: `evaluators` at the point's best design under
/// `settings` (e.g. the problem's settings with a finer uncertainty box and another Floquet
/// method). A verification evaluator that the level's problem bounds (a constraint, the ε
/// constraint) must meet the bound under these settings too, within the optimiser's constraint
/// tolerance on the normalised constraint.
struct ParetoVerification {
  std::vector<std::string> evaluators{};  ///< registered names, at least one
  EvaluatorSettings settings{};
};

/// One verification value of a point, next to what the front's own evaluation gave.
struct VerifiedValue {
  NamedValue value;  ///< under the verification's settings
  /// The same evaluator under the problem's settings at the same design (NaN: the problem
  /// does not name it, or it failed).
  double front{std::numeric_limits<double>::quiet_NaN()};
  bool bounded{false};  ///< the level's problem bounds it (a constraint or the ε constraint)
  double bound{std::numeric_limits<double>::quiet_NaN()};  ///< that bound [its unit]
  bool met{true};  ///< the value is finite and, if bounded, meets the bound
};

/// A design to place against the front (e.g. the sequential design a front is compared with):
/// its variables' values, SI, in the problem's variable order.
struct ParetoReference {
  std::string label{"reference"};
  std::vector<double> values{};
};

/// How a front is traced.
struct ParetoOptions {
  /// The second criterion: an evaluator, the sense in which it is better, its typical magnitude
  /// (the scale of its ε constraint).
  DesignObjective second{};
  /// The ε levels in the second criterion's unit, solved in this order; at least one, finite.
  std::vector<double> levels{};
  /// Level i > 0 starts (start 0) from level i − 1's best design when that is feasible, else
  /// from the problem's own start.
  bool warm_start{true};
  /// The optimiser history of level i (empty function or empty path: none); the options'
  /// history.resume says whether an existing file is replayed.
  std::function<std::string(std::size_t level)> history_path{};
  /// Called after each level (for progress), with the level index.
  std::function<void(std::size_t level, const DesignSolution&)> on_level{};
  /// Checks of every point (none if empty).
  std::optional<ParetoVerification> verify{};
  /// Designs evaluated with both criteria (and verified, if `verify`) once the front is done.
  std::vector<ParetoReference> references{};
};

/// One level's result.
struct ParetoPoint {
  double level{0.0};        ///< ε [unit of the second criterion]
  DesignSolution solution;  ///< the level's run: status, best design, evaluators at both ends
  /// Both criteria at the level's best design [their units]; NaN if an evaluator failed there.
  double objective{std::numeric_limits<double>::quiet_NaN()};
  double second{std::numeric_limits<double>::quiet_NaN()};
  bool feasible{false};   ///< every constraint met, the ε constraint included
  bool dominated{false};  ///< another feasible point is no worse in both and better in one
  std::vector<VerifiedValue> verification;  ///< per ParetoOptions::verify evaluator (or none)
  bool verified{false};                     ///< a verification ran and every value of it is met
};

/// A reference design against the front.
struct ParetoReferencePoint {
  ParetoReference reference;
  Design design;
  std::vector<NamedValue> values;  ///< the problem's evaluators (objective, terms, constraints)
  double objective{std::numeric_limits<double>::quiet_NaN()};
  double second{std::numeric_limits<double>::quiet_NaN()};
  std::vector<VerifiedValue> verification;  ///< as a point's
  bool verified{false};
};

/// The front.
struct ParetoFront {
  std::vector<ParetoPoint> points;               ///< one per level solved, in level order
  bool complete{false};                          ///< every level ran (false: cancelled)
  std::size_t evaluations{0};                    ///< evaluator calls over all levels
  std::size_t replayed{0};                       ///< evaluations recovered from histories
  std::vector<ParetoReferencePoint> references;  ///< per ParetoOptions::references
};

/// Traces the front of `problem`'s objective against `pareto.second` over `pareto.levels`.
/// Throws InputError for an unknown second evaluator, no levels or a non-finite level, an
/// unknown or no verification evaluator, invalid verification settings, a reference with the
/// wrong number of values or outside the bounds (and whatever DesignProblem::Check throws);
/// never throws on non-convergence (see each point's solution.result.status). A cancelled level
/// ends the front (complete = false).
ParetoFront SolveParetoFront(const DesignProblem& problem, const EvaluatorRegistry& registry,
                             const ParetoOptions& pareto, const optimize::OptimizeOptions& options);

/// Marks the dominated points of `points` (feasible points with finite criteria only; the others
/// are left unmarked), criteria compared in their senses.
void MarkDominated(std::vector<ParetoPoint>* points, optimize::Sense objective_sense,
                   optimize::Sense second_sense);

/// The verification of `design` against `problem` (its constraints bound the verification
/// values; `at_design` are the problem's own values there, for VerifiedValue::front): each
/// evaluator of `verify` under its settings. `tolerance` is the allowed normalised violation
/// (value − bound)/scale. Sets *all_met (if not null) to whether every value is met.
std::vector<VerifiedValue> VerifyDesign(const Design& design, const DesignProblem& problem,
                                        const std::vector<NamedValue>& at_design,
                                        const ParetoVerification& verify,
                                        const EvaluatorRegistry& registry, double tolerance,
                                        bool* all_met);

}  // namespace design::parametric
