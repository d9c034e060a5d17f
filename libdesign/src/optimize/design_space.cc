#include "design/optimize/design_space.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "design/core/error.h"
#include "internal.h"

namespace design::optimize {
namespace {

using internal::Fail;
using internal::FormatNumber;

double Clamp01(double u) { return std::min(1.0, std::max(0.0, u)); }

}  // namespace

bool ContinuousParameter::IsValid(std::string* error) const {
  if (name.empty()) return Fail(error, "name: must not be empty");
  if (!std::isfinite(lower))
    return Fail(error, "lower = " + FormatNumber(lower) + ": must be finite");
  if (!std::isfinite(upper))
    return Fail(error, "upper = " + FormatNumber(upper) + ": must be finite");
  if (!(upper > lower)) {
    return Fail(error,
                "upper = " + FormatNumber(upper) + ": must be > lower = " + FormatNumber(lower));
  }
  if (scaling == Scaling::kLog && !(lower > 0.0)) {
    return Fail(error, "lower = " + FormatNumber(lower) + ": must be > 0 for log scaling");
  }
  if (!std::isnan(initial) && !(initial >= lower && initial <= upper)) {
    return Fail(error, "initial = " + FormatNumber(initial) +
                           ": must be NaN or in [lower, upper] = [" + FormatNumber(lower) + ", " +
                           FormatNumber(upper) + "]");
  }
  return true;
}

bool DiscreteParameter::IsValid(std::string* error) const {
  if (name.empty()) return Fail(error, "name: must not be empty");
  if (values.empty()) return Fail(error, "values: must not be empty");
  std::set<double> seen;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return Fail(error, "values[" + std::to_string(i) + "] = " + FormatNumber(values[i]) +
                             ": must be finite");
    }
    if (!seen.insert(values[i]).second) {
      return Fail(error, "values[" + std::to_string(i) + "] = " + FormatNumber(values[i]) +
                             ": appears twice");
    }
  }
  return true;
}

DiscreteParameter IntegerParameter(const std::string& name, int lower, int upper,
                                   const std::string& unit) {
  DESIGN_THROW_UNLESS(upper >= lower, "IntegerParameter " + name +
                                          ": upper = " + std::to_string(upper) +
                                          " must be >= lower = " + std::to_string(lower));
  DiscreteParameter p;
  p.name = name;
  p.unit = unit;
  for (int v = lower; v <= upper; ++v) p.values.push_back(v);
  return p;
}

bool DesignSpace::IsValid(std::string* error) const {
  std::set<std::string> names;
  std::string why;
  for (std::size_t k = 0; k < continuous.size(); ++k) {
    const std::string where = "continuous[" + std::to_string(k) + "] (" + continuous[k].name + ")";
    if (!continuous[k].IsValid(&why)) return Fail(error, where + ": " + why);
    if (!names.insert(continuous[k].name).second) {
      return Fail(error, where + ": name: duplicate");
    }
  }
  for (std::size_t k = 0; k < discrete.size(); ++k) {
    const std::string where = "discrete[" + std::to_string(k) + "] (" + discrete[k].name + ")";
    if (!discrete[k].IsValid(&why)) return Fail(error, where + ": " + why);
    if (!names.insert(discrete[k].name).second) return Fail(error, where + ": name: duplicate");
  }
  if (continuous.empty()) return Fail(error, "continuous: at least one parameter is needed");
  return true;
}

std::size_t DesignSpace::NumDiscreteCombinations() const {
  std::size_t n = 1;
  for (const auto& p : discrete) n *= p.values.size();
  return n;
}

std::vector<double> DesignSpace::DiscreteCombination(std::size_t index) const {
  DESIGN_THROW_UNLESS(index < NumDiscreteCombinations(),
                      "DiscreteCombination: index " + std::to_string(index) + " out of range");
  std::vector<double> values(discrete.size());
  for (std::size_t k = 0; k < discrete.size(); ++k) {
    const std::size_t radix = discrete[k].values.size();
    values[k] = discrete[k].values[index % radix];
    index /= radix;
  }
  return values;
}

Eigen::VectorXd DesignSpace::ToScaled(const Eigen::VectorXd& physical) const {
  DESIGN_THROW_UNLESS(physical.size() == num_continuous(),
                      "ToScaled: " + std::to_string(physical.size()) + " values for " +
                          std::to_string(num_continuous()) + " continuous parameters");
  Eigen::VectorXd u(physical.size());
  for (int k = 0; k < num_continuous(); ++k) {
    const auto& p = continuous[static_cast<std::size_t>(k)];
    const double x = physical[k];
    u[k] = p.scaling == Scaling::kLog ? std::log(x / p.lower) / std::log(p.upper / p.lower)
                                      : (x - p.lower) / (p.upper - p.lower);
    u[k] = Clamp01(u[k]);
  }
  return u;
}

Eigen::VectorXd DesignSpace::ToPhysical(const Eigen::VectorXd& scaled) const {
  DESIGN_THROW_UNLESS(scaled.size() == num_continuous(),
                      "ToPhysical: " + std::to_string(scaled.size()) + " values for " +
                          std::to_string(num_continuous()) + " continuous parameters");
  Eigen::VectorXd x(scaled.size());
  for (int k = 0; k < num_continuous(); ++k) {
    const auto& p = continuous[static_cast<std::size_t>(k)];
    const double u = Clamp01(scaled[k]);
    double v = p.scaling == Scaling::kLog ? p.lower * std::exp(u * std::log(p.upper / p.lower))
                                          : p.lower + u * (p.upper - p.lower);
    x[k] = std::min(p.upper, std::max(p.lower, v));
  }
  return x;
}

Eigen::VectorXd DesignSpace::PhysicalPerScaled(const Eigen::VectorXd& scaled) const {
  const Eigen::VectorXd x = ToPhysical(scaled);
  Eigen::VectorXd d(x.size());
  for (int k = 0; k < num_continuous(); ++k) {
    const auto& p = continuous[static_cast<std::size_t>(k)];
    d[k] = p.scaling == Scaling::kLog ? x[k] * std::log(p.upper / p.lower) : p.upper - p.lower;
  }
  return d;
}

Eigen::VectorXd DesignSpace::InitialScaled() const {
  Eigen::VectorXd u(num_continuous());
  for (int k = 0; k < num_continuous(); ++k) {
    const auto& p = continuous[static_cast<std::size_t>(k)];
    if (std::isnan(p.initial)) {
      u[k] = 0.5;
    } else {
      const double v = p.initial;
      u[k] =
          Clamp01(p.scaling == Scaling::kLog ? std::log(v / p.lower) / std::log(p.upper / p.lower)
                                             : (v - p.lower) / (p.upper - p.lower));
    }
  }
  return u;
}

int DesignSpace::ContinuousIndex(const std::string& name) const {
  for (std::size_t k = 0; k < continuous.size(); ++k) {
    if (continuous[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

int DesignSpace::DiscreteIndex(const std::string& name) const {
  for (std::size_t k = 0; k < discrete.size(); ++k) {
    if (discrete[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

double DesignSpace::Value(const DesignPoint& point, const std::string& name) const {
  const int c = ContinuousIndex(name);
  if (c >= 0) {
    DESIGN_THROW_UNLESS(point.continuous.size() == num_continuous(),
                        "Value: design point has the wrong number of continuous values");
    return point.continuous[c];
  }
  const int d = DiscreteIndex(name);
  DESIGN_THROW_UNLESS(d >= 0, "Value: no parameter called '" + name + "'");
  DESIGN_THROW_UNLESS(point.discrete.size() == discrete.size(),
                      "Value: design point has the wrong number of discrete values");
  return point.discrete[static_cast<std::size_t>(d)];
}

}  // namespace design::optimize
