#include "design/optimize/smooth.h"

#include <cmath>
#include <limits>

#include "design/core/error.h"

namespace design::optimize {

double SmoothMax(const Eigen::Ref<const Eigen::VectorXd>& values, double temperature,
                 Eigen::VectorXd* weights) {
  DESIGN_THROW_UNLESS(
      temperature > 0.0 && std::isfinite(temperature),
      "SmoothMax: temperature = " + std::to_string(temperature) + " must be finite and > 0");
  DESIGN_THROW_UNLESS(values.size() > 0, "SmoothMax: values must not be empty");
  if (values.hasNaN()) {
    if (weights) weights->setConstant(values.size(), std::numeric_limits<double>::quiet_NaN());
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double top = values.maxCoeff();
  // exp((v_i − max)/τ) ∈ (0, 1]: no overflow; the largest term is exactly 1.
  const Eigen::VectorXd e = ((values.array() - top) / temperature).exp().matrix();
  const double sum = e.sum();
  if (weights) *weights = e / sum;
  return top + temperature * std::log(sum);
}

double SmoothMin(const Eigen::Ref<const Eigen::VectorXd>& values, double temperature,
                 Eigen::VectorXd* weights) {
  const Eigen::VectorXd negated = -values;
  return -SmoothMax(negated, temperature, weights);
}

}  // namespace design::optimize
