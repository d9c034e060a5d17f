#pragma once
// Sensitivity of a design's criteria to model parameters the design does not free and the
// source data do not state (a damping ratio chosen by the modeller, a loss factor, AMB rotor
// inertias, U-joint phases): every evaluator of a problem at the design with one parameter
// perturbed at a time, on both sides and at two step sizes, so that the derivative
// d(criterion)/d(parameter) is a central difference checked against the one of half the step,
// and each constraint is judged at the perturbed values.
//
//   const std::vector<ModelParameter> ps = {FindModelParameter(d, "torsion_damping_ratio")};
//   const SensitivityResult r = EvaluateSensitivity(d, problem, ps, BuiltinEvaluators(), {});
//
// The parameters are named as design/parametric/model_parameters.h lists them.

#include <atomic>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "design/parallel/executor.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/model_parameters.h"

namespace design::parametric {

/// How the perturbations are taken.
struct SensitivityOptions {
  double relative_step{0.1};  ///< h of a relative parameter, in (0, 0.9]
  double absolute_step{0.1};  ///< h of an absolute parameter [its unit], > 0
  /// Allowed normalised violation (value − bound)/scale of a constraint at a perturbed value.
  double constraint_tolerance{1e-7};
  parallel::Parallelism parallelism{};  ///< over the perturbed designs
  bool IsValid(std::string* error) const;
};

/// One evaluator against one parameter.
struct SensitivityValue {
  std::string evaluator;
  double nominal{std::numeric_limits<double>::quiet_NaN()};
  /// At p − h, p + h, p − h/2, p + h/2 (NaN where the evaluator failed).
  double minus{std::numeric_limits<double>::quiet_NaN()};
  double plus{std::numeric_limits<double>::quiet_NaN()};
  double minus_half{std::numeric_limits<double>::quiet_NaN()};
  double plus_half{std::numeric_limits<double>::quiet_NaN()};
  /// Central differences of step h and h/2 [evaluator unit / parameter unit], and their
  /// relative difference |D(h) − D(h/2)| / max(|D(h)|, |D(h/2)|) (0 when both are 0): the
  /// check of the derivative (O(h²) truncation: 3/4 of D(h)'s error).
  double derivative{std::numeric_limits<double>::quiet_NaN()};
  double derivative_half{std::numeric_limits<double>::quiet_NaN()};
  double step_agreement{std::numeric_limits<double>::quiet_NaN()};
  /// p/f · df/dp from D(h/2) (NaN where f or p is 0).
  double elasticity{std::numeric_limits<double>::quiet_NaN()};
  /// A constraint of the problem: whether it is met at the nominal value and at p ∓ h.
  bool constrained{false};
  bool met_nominal{true}, met_minus{true}, met_plus{true};
};

/// One parameter.
struct ParameterSensitivity {
  ModelParameter parameter;
  double step{0.0};                      ///< h in the parameter's unit (relative: h · nominal)
  std::vector<SensitivityValue> values;  ///< per evaluator of the problem (EvaluatorNames)
};

struct SensitivityResult {
  std::vector<NamedValue> nominal;  ///< the problem's evaluators at the design
  std::vector<ParameterSensitivity> parameters;
  std::size_t evaluations{0};  ///< designs evaluated (1 + 4 per parameter)
  bool complete{true};         ///< false: cancelled
};

/// Every evaluator of `problem` (objective, terms, constraints) at `design` and at the four
/// perturbations of each parameter, the parameters one at a time. The designs are evaluated in
/// parallel; the result does not depend on the thread count. `cancel` (optional) stops it
/// (complete = false). Throws InputError for invalid options.
SensitivityResult EvaluateSensitivity(const Design& design, const DesignProblem& problem,
                                      const std::vector<ModelParameter>& parameters,
                                      const EvaluatorRegistry& registry,
                                      const SensitivityOptions& options,
                                      const std::atomic<bool>* cancel = nullptr);

}  // namespace design::parametric
