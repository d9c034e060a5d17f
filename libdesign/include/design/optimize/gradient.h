#pragma once
// Gradients of every objective and constraint by finite differences taken in the SCALED
// coordinates u ∈ [0, 1]^n of the design space (design_space.h): a step h_k in u is a fixed
// fraction of each parameter's range (or of its decades for log scaling), so one step size is
// sensible for gains of 10⁻³ and positions of 1 m alike. Steps never leave the box: a central
// difference [q(u + h e_k) − q(u − h e_k)]/(2h) (error O(h²)) becomes a one-sided one
// [q(u ± h e_k) − q(u)]/(±h) (error O(h)) within h of a bound. Results are returned as physical
// gradients ∂q/∂x_k = (∂q/∂u_k)/(dx_k/du_k). A gradient check compares an evaluator's analytic
// gradients with these differences.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "design/optimize/history.h"
#include "design/optimize/problem.h"

namespace design::optimize {

/// Difference formula.
enum class DifferenceScheme {
  kCentral,  ///< 2n extra evaluations, error O(h²); one-sided next to a bound
  kForward,  ///< n extra evaluations, error O(h); backward next to the upper bound
};

/// Finite-difference settings.
struct FiniteDifferenceOptions {
  /// Formula.
  DifferenceScheme scheme{DifferenceScheme::kCentral};
  /// h: step in scaled units (fraction of the unit box); in (0, 0.1]. The default 1e-6 balances
  /// the O(h²) truncation of central differences against round-off ε/h for smooth models
  /// evaluated to ~1e-13 relative; models with solver tolerances (Floquet, iterative
  /// equilibria) need h ≈ (their relative accuracy)^(1/3) for central, ^(1/2) for forward.
  double step{1e-6};
  /// Per-parameter steps h_k (scaled units); empty: `step` for every parameter; otherwise one
  /// per continuous parameter, each in (0, 0.1].
  std::vector<double> steps;

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// The evaluation at `point` with objective_gradients and constraint_gradients filled by
/// finite differences (physical units). Every perturbed point goes through `store` (may be
/// null), so it is cached and in the history. A NaN at any perturbed point gives NaN entries.
/// Exceptions from the evaluator propagate.
Evaluation FiniteDifferenceGradients(const Problem& problem, Evaluator& evaluator,
                                     EvaluationStore* store, const DesignPoint& point,
                                     const FiniteDifferenceOptions& options);

/// Gradient check settings.
struct GradientCheckOptions {
  /// Differences to compare against (central is the accurate choice).
  FiniteDifferenceOptions differences;
  /// Largest acceptable error, measured on the scaled, normalised derivatives
  /// d_qk = ∂(q/σ_q)/∂u_k as |d_analytic − d_fd| / max(1, |d_analytic|, |d_fd|); > 0.
  double tolerance{1e-5};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// Outcome of a gradient check.
struct GradientCheckResult {
  bool ok{false};                     ///< every entry within tolerance
  double worst_error{0.0};            ///< the largest error (definition in GradientCheckOptions)
  std::string worst_entry;            ///< e.g. "d constraint 'disk' / d 'y'"
  Eigen::MatrixXd analytic;           ///< physical ∂q/∂x: rows objectives then constraints
  Eigen::MatrixXd finite_difference;  ///< the same by finite differences
  std::string message;                ///< one line for the user
};

/// Compares problem.make_evaluator()'s analytic gradients (ProvidesGradients() must be true,
/// else InputError) with finite differences at `point`.
GradientCheckResult CheckGradients(const Problem& problem, const DesignPoint& point,
                                   const GradientCheckOptions& options);

}  // namespace design::optimize
