#pragma once
// A design problem whose objective is the worst of an evaluator over the uncertainty grid (a
// grid evaluator, EvaluatorInfo::grid), solved by the robust driver (robust_design.h): optimise
// over a critical set of grid points, verify the optimum over its full grid, grow the set until
// they agree. The objective's other terms and the constraints are evaluated as in MakeProblem.
//
// This is how the design layer solves min-max problems whose full grid is far too expensive for
// every optimiser evaluation (a Configuration I box of worst Floquet exponents: ~35–75 s on two
// cores): any variables, any grid evaluator, any constraints, on the NLopt/Ipopt drivers and the
// parallel multistart.
//
//   DesignProblem p = ...;  // objective: worst_floquet_exponent_per_s, minimise
//   RobustSolveOptions o;
//   o.robust.optimize = [&](int round) { optimize::OptimizeOptions oo; ...; return oo; };
//   const RobustDesignSolution s = SolveRobustDesignProblem(p, BuiltinEvaluators(), o);

#include <functional>
#include <string>
#include <vector>

#include "design/parallel/executor.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/robust_design.h"

namespace design::parametric {

/// Checks what the critical-set driver needs beyond DesignProblem::Check: the objective is a
/// grid evaluator, minimised (its grid worst is the largest value), and every variable is
/// continuous (the driver's rounds hand continuous optima to each other). Throws InputError.
void CheckRobustDesignProblem(const DesignProblem& problem, const EvaluatorRegistry& registry);

/// Options of SolveRobustDesignProblem.
struct RobustSolveOptions {
  /// The active-set loop and each round's optimiser (driver, starts, journal, cancel).
  RobustDesignOptions robust{};
  /// Parallelism of each full-grid verification (its points).
  parallel::Parallelism verification_parallelism{};
  /// Resume: a stored verification of `tag` (fills *v and returns true) or false. May be empty.
  std::function<bool(const std::string& tag, GridVerification* v)> load_verification{};
  /// Evaluates a verification's grid point by point instead of the evaluator's over_grid (when
  /// the objective's GridEvaluator has `points`): `points` is the design's grid, `at(p, ws)` g
  /// at one point with the caller's per-thread workspace; returns g at every point in order, or
  /// an empty vector if interrupted. The verification is then the same as over_grid's, bit for
  /// bit (at_points equals over_grid at a grid point). E.g. a journalled sweep, which resumes
  /// point by point and is shared out over MPI ranks (design_optimization). May be empty.
  std::function<std::vector<double>(
      const std::string& tag, const std::vector<GridPoint>& points,
      const std::function<double(const GridPoint& p, GridWorkspace* workspace)>& at)>
      evaluate_points{};
  /// Called with every complete verification (e.g. to store it for a resume). May be empty.
  std::function<void(const std::string& tag, const GridVerification& v)> save_verification{};
};

/// The robust problem of `problem` for SolveRobustDesign: Problem() evaluates the objective as
/// the max of its grid form over the critical set (one GridWorkspace per optimiser thread, so a
/// structure's models are built once per thread while only controller variables move), Verify()
/// over the design's full grid. `problem`, `registry` and `options` must outlive it.
class DesignGridProblem final : public RobustDesignProblem {
 public:
  DesignGridProblem(const DesignProblem& problem, const EvaluatorRegistry& registry,
                    const RobustSolveOptions& options);
  optimize::Problem Problem(const std::vector<GridPoint>& critical,
                            const std::vector<double>& start) const override;
  GridVerification Verify(const std::vector<double>& x, const std::string& tag) const override;

  /// The design at continuous point `x` (SI, in variable order).
  Design DesignAt(const std::vector<double>& x) const;

 private:
  const DesignProblem& problem_;
  const EvaluatorRegistry& registry_;
  const RobustSolveOptions& options_;
};

/// What SolveRobustDesignProblem found.
struct RobustDesignSolution {
  RobustDesignResult robust{};            ///< rounds, verifications, agreement, best round
  std::vector<double> best_values{};      ///< per variable, SI (the start if no round ran)
  Design best{};                          ///< the best verified design
  std::vector<NamedValue> at_baseline{};  ///< objective (its grid worst), terms, constraints
  std::vector<NamedValue> at_best{};      ///< the same at the best design
};

/// Checks the problem (CheckRobustDesignProblem) and runs the active-set loop from the
/// variables' initial values. The objective at the baseline and at the best design is the worst
/// of their full-grid verifications (not evaluated again); the terms and constraints are
/// evaluated there. Never throws on non-agreement or interruption (see robust.status).
RobustDesignSolution SolveRobustDesignProblem(const DesignProblem& problem,
                                              const EvaluatorRegistry& registry,
                                              const RobustSolveOptions& options);

}  // namespace design::parametric
