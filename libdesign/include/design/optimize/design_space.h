#pragma once
// A design space: named, bounded, scaled parameters (PID gains, bias current, AMB positions,
// filter corners, ply angles ...). Continuous parameters are what the drivers move; they are
// mapped onto the unit box [0, 1]^n so that every solver sees O(1) variables whatever their
// units (linear scaling u = (x − a)/(b − a), or log scaling u = ln(x/a)/ln(b/a) for quantities
// spanning decades, e.g. PID gains). Discrete parameters (an integer or a choice among listed
// values, e.g. the number of AMBs) are never relaxed: the optimiser enumerates every combination
// as an outer loop and runs the continuous problem for each.

#include <Eigen/Dense>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace design::optimize {

/// How a continuous parameter maps onto its scaled coordinate u ∈ [0, 1].
enum class Scaling {
  kLinear,  ///< u = (x − lower)/(upper − lower)
  kLog,     ///< u = ln(x/lower)/ln(upper/lower); requires 0 < lower < upper
};

/// A bounded continuous design parameter.
struct ContinuousParameter {
  /// Unique name, e.g. "kp" (also the key in history files and reports).
  std::string name;
  /// SI unit of the physical value, for reports only, e.g. "A/m".
  std::string unit;
  /// Lower bound (physical, in `unit`); finite; > 0 for log scaling.
  double lower{0.0};
  /// Upper bound (physical); finite, > lower.
  double upper{1.0};
  /// Mapping onto the scaled coordinate.
  Scaling scaling{Scaling::kLinear};
  /// Starting value of start 0 (physical, in [lower, upper]); NaN: the centre of the scaled box.
  double initial{std::numeric_limits<double>::quiet_NaN()};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// A discrete design parameter: one of `values` (an integer range is a list of integers).
struct DiscreteParameter {
  /// Unique name (among continuous and discrete parameters).
  std::string name;
  /// SI unit of the values, for reports only ("" for counts).
  std::string unit;
  /// The admissible values, non-empty, distinct, finite.
  std::vector<double> values;

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// A discrete parameter taking every integer in [lower, upper].
DiscreteParameter IntegerParameter(const std::string& name, int lower, int upper,
                                   const std::string& unit = "");

/// One design point in physical units: the continuous values (in the order of
/// DesignSpace::continuous) and the discrete values (in the order of DesignSpace::discrete).
struct DesignPoint {
  Eigen::VectorXd continuous;    ///< physical values, one per continuous parameter
  std::vector<double> discrete;  ///< one of each discrete parameter's values
};

/// The design space. Immutable once built; all methods are const and thread-safe.
struct DesignSpace {
  std::vector<ContinuousParameter> continuous;  ///< moved by the drivers
  std::vector<DiscreteParameter> discrete;      ///< enumerated as an outer loop

  /// True if every parameter is valid and names are unique; otherwise names the bad field,
  /// e.g. "continuous[1] (ki): lower = 0 must be > 0 for log scaling".
  bool IsValid(std::string* error) const;

  /// Number of continuous parameters n.
  int num_continuous() const { return static_cast<int>(continuous.size()); }
  /// Number of combinations of the discrete parameters (1 when there are none).
  std::size_t NumDiscreteCombinations() const;
  /// Discrete values of combination `index` ∈ [0, NumDiscreteCombinations()), mixed radix with
  /// the first discrete parameter varying fastest.
  std::vector<double> DiscreteCombination(std::size_t index) const;

  /// Physical → scaled coordinates (clamped into [0, 1]).
  Eigen::VectorXd ToScaled(const Eigen::VectorXd& physical) const;
  /// Scaled → physical coordinates (u clamped into [0, 1] first, result clamped into the bounds).
  Eigen::VectorXd ToPhysical(const Eigen::VectorXd& scaled) const;
  /// dx_k/du_k at the scaled point u (diagonal of the Jacobian of ToPhysical): (b − a) for
  /// linear, x ln(b/a) for log scaling.
  Eigen::VectorXd PhysicalPerScaled(const Eigen::VectorXd& scaled) const;
  /// Start 0's scaled point: each `initial`, or 0.5 where it is NaN.
  Eigen::VectorXd InitialScaled() const;

  /// Index of the continuous parameter called `name`, or −1.
  int ContinuousIndex(const std::string& name) const;
  /// Index of the discrete parameter called `name`, or −1.
  int DiscreteIndex(const std::string& name) const;
  /// Value of the parameter `name` (continuous or discrete) at `point`; throws InputError for
  /// an unknown name.
  double Value(const DesignPoint& point, const std::string& name) const;
};

}  // namespace design::optimize
