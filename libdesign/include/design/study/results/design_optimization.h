#pragma once
// The typed results of the `design_optimization` study and their results.json form.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "design/optimize/optimize.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/pareto.h"
#include "design/parametric/robust_design.h"
#include "design/parametric/sensitivity.h"
#include "design/robust/robust_stability.h"

namespace design::study {

/// What a `design_optimization` study reports. Which parts are present depends on the study
/// file: an optimisation (plain, or with [driver] scheme = "critical_set" also its active-set
/// loop), a Pareto front ([pareto]), a sensitivity ([sensitivity], at the optimum or at a given
/// design).
struct DesignOptimizationStudyResults {
  /// A design variable with its bounds, baseline and optimum.
  struct Variable {
    parametric::DesignVariable variable{};  ///< name, kind, bounds [SI unit of the kind]
    double baseline{};                      ///< the baseline design's value [SI]
    std::optional<double> optimum{};        ///< the optimum's value [SI] (none: no optimum)
    std::string at_bound{};                 ///< "lower", "upper" or "" (written with the optimum)
  };
  /// An optimisation: its driver, result and the evaluators at the baseline and the optimum.
  struct Optimisation {
    optimize::Driver driver{optimize::Driver::kNlopt};                      ///< the driver
    optimize::NloptAlgorithm algorithm{optimize::NloptAlgorithm::kCobyla};  ///< NLopt's algorithm
    double difference_step{};  ///< Ipopt's central-difference step [scaled variables]
    /// The result (status, message, feasible, constraints, starts) of the optimisation, or of
    /// the best verified round of the critical-set scheme.
    optimize::OptimizeResult result{};
    std::size_t evaluations{};  ///< evaluator calls of the whole run [-]
    std::size_t replayed{};     ///< of which replayed from journals [-]
    double wall_seconds{};      ///< the optimisation's wall time (critical set: the loop's) [s]
    std::vector<Variable> variables{};  ///< in the problem's order
    /// The nominal torsion mode's decay rate at the optimum [1/s] (when the worst Floquet
    /// exponent is an evaluator).
    std::optional<double> torsion_floor_per_s{};
    /// The least-damped bending mode at the optimum and the range the gains move its damping
    /// (when ncv_min_bending_damping_ratio is an evaluator and such a mode exists).
    std::optional<robust::BendingDampingFloor> bending_damping_floor{};
    std::vector<parametric::NamedValue> baseline{};  ///< the evaluators at the baseline
    std::vector<parametric::NamedValue> optimum{};   ///< the evaluators at the optimum
  };
  /// The active-set loop of the critical-set scheme.
  struct CriticalSet {
    parametric::RobustDesignResult result{};     ///< the robust driver's result
    std::vector<std::string> round_histories{};  ///< each round's journal (file name), in order
    double agreement_tolerance{};  ///< critical set vs full grid [unit of the objective]
    /// Critical points follow each design's combination speeds within this relative distance
    /// (unset: they stay at the base speeds).
    std::optional<double> track_fraction{};
  };
  /// The ε-constraint front.
  struct Pareto {
    std::string objective{};               ///< the objective's evaluator
    std::string second{};                  ///< the second criterion's evaluator
    bool second_maximized{false};          ///< the second criterion is maximised
    parametric::ParetoFront front{};       ///< the levels and the reference designs
    std::vector<std::string> variables{};  ///< the design variables' names, in order
    /// The [pareto.verify] evaluators (unset: no verification).
    std::optional<std::vector<std::string>> verify_evaluators{};
    std::size_t unverified_levels{};                 ///< levels whose verification failed [-]
    std::vector<parametric::NamedValue> baseline{};  ///< the evaluators at the baseline
  };
  /// The sensitivity to model parameters at a design.
  struct Sensitivity {
    std::string at{};                        ///< which design, in words
    std::vector<std::string> evaluators{};   ///< the problem's evaluators, in order
    parametric::SensitivityResult result{};  ///< nominal values and per-parameter differences
    double relative_step{};                  ///< h of relative parameters [-]
    double absolute_step{};                  ///< h of absolute parameters [their unit]
  };

  /// [sensitivity.at]: the given design by variable name [SI] (nothing is optimised).
  std::optional<std::vector<std::pair<std::string, double>>> sensitivity_design{};
  std::optional<Optimisation> optimisation{};  ///< written at the top level
  std::optional<CriticalSet> critical_set{};   ///< with the critical-set scheme
  std::optional<Pareto> pareto{};              ///< with [pareto] ("baseline" and "pareto")
  std::optional<Sensitivity> sensitivity{};    ///< with [sensitivity]
};

/// The results.json form: the optimisation's keys at the top level (driver, status, message,
/// feasible, evaluations, replayed, variables, torsion_floor_per_s?, bending_damping_floor?,
/// baseline, optimum, constraints, starts, wall_seconds), then critical_set, baseline and pareto,
/// sensitivity_design and sensitivity where present. Non-finite sensitivity values, failed
/// evaluator values and the best round of a loop without rounds are written as null.
nlohmann::json ToJson(const DesignOptimizationStudyResults& r);

}  // namespace design::study
