#include "design/parametric/sensitivity.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"
#include "design/core/validation.h"

namespace design::parametric {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whether every constraint of `problem` on `name` holds at `value`.
bool Met(const DesignProblem& problem, const std::string& name, double value, double tolerance,
         bool* constrained) {
  bool met = true;
  for (const DesignConstraint& c : problem.constraints) {
    if (c.evaluator != name) continue;
    *constrained = true;
    met = met && std::isfinite(value) && NormalisedViolation(c, value) <= tolerance;
  }
  return met;
}

}  // namespace

bool SensitivityOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) { return Fail(error, m); };
  if (!(relative_step > 0 && relative_step <= 0.9))
    return fail("relative_step must be in (0, 0.9]");
  if (!(absolute_step > 0 && std::isfinite(absolute_step))) {
    return fail("absolute_step must be finite and > 0");
  }
  if (!(constraint_tolerance >= 0 && std::isfinite(constraint_tolerance))) {
    return fail("constraint_tolerance must be finite and >= 0");
  }
  return parallelism.IsValid(error);
}

SensitivityResult EvaluateSensitivity(const Design& design, const DesignProblem& problem,
                                      const std::vector<ModelParameter>& parameters,
                                      const EvaluatorRegistry& registry,
                                      const SensitivityOptions& options,
                                      const std::atomic<bool>* cancel) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "SensitivityOptions: " + error);
  const std::vector<std::string> names = EvaluatorNames(problem);
  for (const std::string& n : names) registry.Get(n);
  // Design 0 the nominal, then per parameter p − h, p + h, p − h/2, p + h/2.
  constexpr double kFactors[4] = {-1.0, 1.0, -0.5, 0.5};
  std::vector<Design> designs = {design};
  std::vector<double> steps;
  for (const ModelParameter& p : parameters) {
    DESIGN_THROW_UNLESS(static_cast<bool>(p.set), "ModelParameter '" + p.name + "' has no setter");
    const double h = p.relative ? options.relative_step * p.nominal : options.absolute_step;
    steps.push_back(h);
    for (double f : kFactors) {
      Design x = design;
      p.set(&x, p.nominal + f * h);
      designs.push_back(std::move(x));
    }
  }
  std::vector<std::vector<NamedValue>> values(designs.size());
  const parallel::ParallelForSummary done = parallel::ParallelForIndex(
      options.parallelism, designs.size(),
      [&](std::size_t k, int) {
        values[k] = EvaluateAll(designs[k], names, registry, problem.settings);
      },
      cancel);
  SensitivityResult out;
  out.complete = !done.cancelled;
  out.evaluations = done.completed;
  if (!out.complete) return out;
  out.nominal = values[0];
  const double tol = options.constraint_tolerance;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    ParameterSensitivity ps;
    ps.parameter = parameters[i];
    ps.step = steps[i];
    const double h = steps[i];
    for (const std::string& n : names) {
      if (std::any_of(ps.values.begin(), ps.values.end(),
                      [&](const SensitivityValue& v) { return v.evaluator == n; })) {
        continue;  // an evaluator named twice (objective and constraint) once
      }
      SensitivityValue v;
      v.evaluator = n;
      v.nominal = ValueOf(values[0], n);
      v.minus = ValueOf(values[1 + 4 * i], n);
      v.plus = ValueOf(values[2 + 4 * i], n);
      v.minus_half = ValueOf(values[3 + 4 * i], n);
      v.plus_half = ValueOf(values[4 + 4 * i], n);
      v.derivative = (v.plus - v.minus) / (2 * h);
      v.derivative_half = (v.plus_half - v.minus_half) / h;
      const double scale = std::max(std::abs(v.derivative), std::abs(v.derivative_half));
      v.step_agreement = scale == 0 ? 0.0 : std::abs(v.derivative - v.derivative_half) / scale;
      const double p0 = ps.parameter.nominal;
      v.elasticity = (v.nominal != 0 && p0 != 0) ? v.derivative_half * p0 / v.nominal : kNaN;
      v.met_nominal = Met(problem, n, v.nominal, tol, &v.constrained);
      v.met_minus = Met(problem, n, v.minus, tol, &v.constrained);
      v.met_plus = Met(problem, n, v.plus, tol, &v.constrained);
      ps.values.push_back(v);
    }
    out.parameters.push_back(std::move(ps));
  }
  return out;
}

}  // namespace design::parametric
