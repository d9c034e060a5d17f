#pragma once
// An optimisation problem: a design space, objectives and constraints, and a user evaluator
// that returns every objective and constraint of a design point from ONE evaluation (one model
// build per design point). The evaluator is made per thread by a factory (Pinocchio's
// Model/Data pattern: the evaluator owns the mutable workspace, e.g. a model builder and its
// Floquet workspace), so parallel drivers never share mutable state.
//
// Conventions. The drivers minimise the scalar
//   F(x) = Σ_i w_i s_i f_i(x) / σ_i,      s_i = +1 (minimise) or −1 (maximise),
// subject to the normalised constraints
//   c_j(x) = (g_j(x) − b_j)/σ_j ≤ 0   (type ≤)     or    c_j(x) = (b_j − g_j(x))/σ_j ≤ 0   (type
//   ≥),
// with σ the user's typical magnitudes (scales) so that F and c_j are O(1).

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "design/optimize/design_space.h"

namespace design::optimize {

/// Minimise or maximise an objective.
enum class Sense { kMinimize, kMaximize };

/// g ≤ bound or g ≥ bound.
enum class Bound { kLessEqual, kGreaterEqual };

/// An objective quantity.
struct Objective {
  /// Name, e.g. "robust_margin" (history and reports).
  std::string name;
  /// SI unit, e.g. "1/s" (reports only).
  std::string unit;
  /// Minimise or maximise.
  Sense sense{Sense::kMinimize};
  /// σ: typical magnitude (same unit); > 0. F uses f/σ.
  double scale{1.0};
  /// w: weight in the scalar F (dimensionless); ≥ 0, finite. Weight 0 records a monitor only.
  double weight{1.0};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// An inequality constraint g ≤ bound or g ≥ bound.
struct Constraint {
  /// Name, e.g. "peak_sensitivity" (history and reports).
  std::string name;
  /// SI unit of g and bound (reports only).
  std::string unit;
  /// Which side of the bound is feasible.
  Bound type{Bound::kLessEqual};
  /// b: the bound, in `unit`; finite.
  double bound{0.0};
  /// σ: typical magnitude of g − b (same unit); > 0. Tolerances apply to (g − b)/σ.
  double scale{1.0};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// Everything one evaluation returns. Values are physical (in each quantity's unit); NaN marks a
/// failed evaluation (e.g. a model that could not be built) and is reported, never hidden.
struct Evaluation {
  /// f_i, one per Problem::objectives, in order.
  std::vector<double> objectives;
  /// g_j, one per Problem::constraints, in order.
  std::vector<double> constraints;
  /// ∂f_i/∂x (physical units per physical parameter unit), one vector of size n per objective;
  /// filled only by evaluators with ProvidesGradients() (empty otherwise).
  std::vector<Eigen::VectorXd> objective_gradients;
  /// ∂g_j/∂x, likewise.
  std::vector<Eigen::VectorXd> constraint_gradients;

  /// True if no objective or constraint value is NaN or infinite.
  bool IsFinite() const;
};

/// Thrown by an evaluator (or by the cancel flag) to stop a whole run, e.g. on user interrupt.
/// The run returns Status::kCancelled with everything evaluated so far kept (and in the history).
class Cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The user's evaluation of a design point. One instance is used by one thread at a time; it
/// may keep mutable scratch (models, workspaces). Evaluate must be deterministic — the same
/// point gives bit-identical values — for resumed runs and thread-count invariance to hold.
/// It may throw: the drivers catch, stop the affected start and report (exceptions never cross
/// a solver's C callback).
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  /// Fills every objective and constraint of `point` (and gradients if ProvidesGradients()).
  virtual void Evaluate(const DesignPoint& point, Evaluation* out) = 0;
  /// True if Evaluate also fills the physical gradients of every objective and constraint with
  /// respect to the continuous parameters (then no finite differences are taken).
  virtual bool ProvidesGradients() const { return false; }
};

/// Makes one evaluator (called once per worker thread; must be safe to call concurrently).
using EvaluatorFactory = std::function<std::unique_ptr<Evaluator>()>;

/// A factory of evaluators that call a stateless, thread-safe function.
EvaluatorFactory MakeEvaluatorFactory(
    std::function<void(const DesignPoint& point, Evaluation* out)> evaluate,
    bool provides_gradients = false);

/// The problem. Immutable; shared read-only by all threads of a run.
struct Problem {
  /// Parameters and bounds.
  DesignSpace space;
  /// At least one objective with a positive weight.
  std::vector<Objective> objectives;
  /// Inequality constraints (may be empty).
  std::vector<Constraint> constraints;
  /// Makes the per-thread evaluator; required.
  EvaluatorFactory make_evaluator;

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;

  /// The scalar F of an evaluation (see the file comment); NaN if any weighted objective is.
  double ScalarObjective(const Evaluation& evaluation) const;
  /// The normalised constraints c_j ≤ 0 of an evaluation.
  Eigen::VectorXd NormalisedConstraints(const Evaluation& evaluation) const;
  /// max(0, max_j c_j): the normalised violation (0 when there are no constraints; NaN if a c_j
  /// is).
  double MaxViolation(const Evaluation& evaluation) const;
};

}  // namespace design::optimize
