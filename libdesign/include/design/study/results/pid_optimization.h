#pragma once
// The typed results of the `pid_optimization` study and their results.json form.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "design/control/frequency_placement.h"
#include "design/control/frequency_response.h"
#include "design/control/synchronous_response.h"
#include "design/optimize/optimize.h"
#include "design/parametric/robust_design.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/robust/robust_stability.h"

namespace design::study {

/// What a `pid_optimization` study reports: how it optimised, every active-set round, the final
/// critical set, the Table 4.5 and the optimised designs (each over its full box) and the
/// (kp, kd) map's summary.
struct PidOptimizationStudyResults {
  /// The method, as configured.
  struct Method {
    optimize::NloptAlgorithm algorithm{optimize::NloptAlgorithm::kCobyla};  ///< the NLopt driver
    double exponent_scale_per_s{};       ///< σ of F = worst / σ + w × peak sensitivity [1/s]
    double tie_break_weight{};           ///< w of F [-]
    int starts{};                        ///< multistart starts per round [-]
    int max_evaluations_per_start{};     ///< [-]
    double agreement_tolerance_per_s{};  ///< critical set vs full box [1/s]
    /// Critical points follow each design's combination speeds within this relative distance
    /// (unset: they do not move).
    std::optional<double> track_fraction{};
  };
  /// One active-set round.
  struct Round {
    parametric::RobustRound round{};  ///< the round as the robust driver reports it (x in SI)
    bool ki_free{false};              ///< x[2] is k_i (written as ki_A_m_s)
    double full_box_worst_exponent_per_s{};  ///< its optimum over the full box [1/s]
    double full_box_S{};                     ///< S (Eq. 4.29) of its optimum [-]
    std::string history{};                   ///< the round's evaluation journal (file name)
    /// The free AMB positions of its optimum by AMB name [m] (empty: none free, not written).
    std::vector<std::pair<std::string, double>> amb_positions_m{};
  };
  /// A point of the final critical set.
  struct CriticalSetPoint {
    robust::DrivelineOperatingPoint point{};  ///< the operating point
    double speed_rad_s{};                     ///< the set's own speed [rad/s]
    std::size_t case_index{};                 ///< kinematic case of the box (written as "case")
  };
  /// The refined sensitivity peak of a design's nominal loop.
  struct RefinedPeak {
    control::RefinedSensitivityPeak peak{};  ///< its magnitude, frequency and axis
    double speed_rad_s{};                    ///< the sensitivity speed it lies at [rad/s]
  };
  /// A design over its full box.
  struct FullBox {
    std::size_t points{};                           ///< box points [-]
    std::size_t unstable_points{};                  ///< [-]
    double robust_stability_index_S{};              ///< S (Eq. 4.29) [-]
    double worst_exponent_per_s{};                  ///< max Re λ over the box [1/s]
    robust::DrivelineOperatingPoint worst_point{};  ///< where
  };
  /// AMB positions of a design whose placement is free.
  struct Placement {
    std::vector<std::pair<std::string, double>> amb_positions_m{};  ///< every AMB by name [m]
    double levitation_limit_kp_A_m{};  ///< the levitation limit at those positions [A/m]
  };
  /// The peak current and force of one AMB at the reference imbalance.
  struct ImbalanceAmb {
    std::string name{};       ///< the AMB
    control::AmbPeak peak{};  ///< speeds [rad/s] (written in RPM)
  };
  /// The imbalance sweep of a design.
  struct Imbalance {
    bool nominal_loop_stable{false};   ///< the phasors are steady states
    double max_current_ratio{};        ///< [-]
    double max_force_ratio{};          ///< [-]
    std::size_t speeds{};              ///< speeds swept [-]
    std::vector<ImbalanceAmb> ambs{};  ///< per AMB
  };
  /// The frequency placement of a design.
  struct FrequencyPlacement {
    double min_separation{};  ///< the evaluator's value [-]
    /// Where it is; the worst mode is written when result.min_separation is finite.
    control::FrequencyPlacementResult result{};
  };
  /// The optimiser's verdict on the optimised design.
  struct Optimum {
    std::vector<optimize::ConstraintReport> constraints{};  ///< at the optimum
    optimize::Status status{optimize::Status::kConverged};  ///< of its round's optimisation
  };
  /// One reported design.
  struct Design {
    double kp_A_m{};               ///< [A/m]
    double kd_A_s_m{};             ///< [A s/m]
    double ki_A_m_s{};             ///< [A/(m s)]
    double torsion_floor_per_s{};  ///< decay rate of the nominal torsion mode [1/s]
    robust::BendingDampingFloor bending_damping_floor{};  ///< written null when not found
    FullBox full_box{};                                   ///< over its full box
    double critical_set_worst_exponent_per_s{};           ///< over the final critical set [1/s]
    double objective_F{};                                 ///< F over the final critical set [-]
    double peak_sensitivity{};  ///< the criterion: max of the grid (zone derived from it) [-]
    std::optional<RefinedPeak> peak_sensitivity_refined{};  ///< null when not computed
    double min_bending_damping_ratio{};                     ///< [-] (NaN: no bending mode)
    double kp_over_levitation_limit{};                      ///< [-]
    std::optional<Placement> placement{};                   ///< when AMB positions are free
    std::optional<Imbalance> imbalance{};                   ///< when the imbalance criterion is on
    std::optional<FrequencyPlacement> frequency_placement{};  ///< when placement is on
    std::optional<Optimum> optimum{};                         ///< the optimised design only
  };
  /// The (kp, kd) map's summary.
  struct GainMap {
    bool full_box{false};          ///< each design over its full box (else the critical set)
    bool verdict_only{false};      ///< full box, each design stopped at its first unstable point
    std::size_t designs{};         ///< [-]
    std::size_t stable_designs{};  ///< [-]
    std::size_t stable_feasible_designs{};  ///< [-]
    std::string table{};                    ///< the map's CSV file
  };

  int modes{};                                   ///< retained modes of the reduced driveline [-]
  int closed_loop_states{};                      ///< states of its closed loop [-]
  double levitation_limit_kp_A_m{};              ///< at the baseline AMB positions [A/m]
  Method method{};                               ///< how it optimised
  int optimised_round{};                         ///< the round whose optimum is reported
  std::vector<Round> rounds{};                   ///< every round, in order
  int full_box_verifications{};                  ///< [-]
  bool verification_agreed{false};               ///< the last round agreed within the tolerance
  std::size_t evaluations{};                     ///< optimiser evaluations over all rounds [-]
  std::size_t replayed{};                        ///< of which replayed from journals [-]
  std::vector<CriticalSetPoint> critical_set{};  ///< the final critical set
  Design thesis_design{};                        ///< the Table 4.5 start design
  Design optimised_design{};                     ///< the reported optimum
  /// The optimised gains with the AMBs at the baseline positions (when positions are free).
  std::optional<Design> optimised_gains_at_baseline_positions{};
  std::optional<GainMap> gain_map{};  ///< when the map was drawn
  double wall_seconds{};              ///< the study's wall time [s]
};

/// The results.json form: {model, levitation_limit_kp_A_m, method, optimised_round, rounds,
/// full_box_verifications, verification_agreed, evaluations, replayed, critical_set,
/// thesis_design, optimised_design, optimised_gains_at_baseline_positions?, gain_map?,
/// wall_seconds}.
nlohmann::json ToJson(const PidOptimizationStudyResults& r);

}  // namespace design::study
