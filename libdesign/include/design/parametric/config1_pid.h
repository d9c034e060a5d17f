#pragma once
// The Configuration I PID design problem (thesis Ch. 4.4): the per-design evaluation — the worst
// Floquet exponent over a set of critical operating points of the AMB-NCV driveline, and the
// nominal constraints (levitation, bending damping, ISO 14839-3 sensitivity, AMB current and
// force at a reference imbalance, frequency placement) — and the optimisation problem built on
// it. The `pid_optimization` study kind reads its input into these and runs the active-set loop
// (optimise over the critical set, verify over the full box, grow the set) on top of them.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "design/optimize/problem.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/robust_stability.h"

namespace design::parametric::config1_pid {

/// What a design is judged by (the study file's [objective] and [constraints]).
struct Criteria {
  /// k_p ≥ levitation_factor × the levitation limit (thesis Ch. 4.4.1: S = 0 below it) [-].
  double levitation_factor{1.2};
  /// Smallest damping ratio of the nominal closed loop's underdamped bending modes at Ω = 0
  /// (NominalModalSummary, the Table 4.6 rows) [-].
  double min_bending_damping_ratio{0.003};
  /// Largest peak sensitivity of any axis (ISO 14839-3 zone A/B boundary: 3) [-].
  double max_peak_sensitivity{3.0};
  /// Speeds at which the nominal loop's sensitivity is evaluated [rad/s].
  std::vector<double> sensitivity_speeds_rad_s{0.0};
  /// Frequency grid of the sensitivity peak: log-spaced [Hz] with this many points.
  double sensitivity_low_hz{1.0};
  double sensitivity_high_hz{2000.0};  ///< see sensitivity_low_hz
  int sensitivity_points{300};         ///< see sensitivity_low_hz
  /// Scale of the worst exponent in the scalar objective F [1/s].
  double exponent_scale_per_s{0.01};
  /// Weight of the peak sensitivity (scale 1) in F: the tie-break on the torsion plateau [-].
  double tie_break_weight{0.01};

  /// AMB demand at the reference imbalance ([imbalance]): evaluated and reported when set.
  bool imbalance{false};
  /// The reference imbalance (thesis Eq. 4.5 on every shaft; e_cc from the file).
  robust::ReferenceImbalance reference_imbalance{};
  /// The speed sweep; its base speeds are the box's (set by PidStudyModel) [rad/s].
  control::SynchronousSweepOptions imbalance_sweep{};
  /// Evaluate the imbalance on the study's basis plus one static correction mode per AMB axis
  /// (a second driveline built once): the plain 20-mode basis is ~10 % off at the AMBs against
  /// the full FE model, the corrected one 1e-4 (tests/robust/amb_imbalance_test.cc).
  bool imbalance_static_correction{true};
  /// Constraints on the peak control current / MaxControlCurrent and peak force / peak force
  /// capacity over the AMBs (≤ bound) [-]; ≤ 0: not a constraint (reported only).
  double max_current_ratio{0.0};
  double max_force_ratio{0.0};  ///< see max_current_ratio

  /// Frequency placement of the nominal modes ([frequency_placement]): reported when set.
  bool placement{false};
  control::FrequencyPlacementOptions placement_options{};  ///< band, orders, cap, damping
  /// Constraint: smallest relative separation ≥ bound [-]; ≤ 0: not a constraint.
  double min_frequency_separation{0.0};
};

/// Reported separation when no mode qualifies (FrequencyPlacementResult: +inf) [-].
inline constexpr double kNoModeSeparation = 100.0;

/// One operating point of the critical set: a speed and a kinematic case of the box.
struct CriticalPoint {
  double speed_rad_s{0.0};
  std::size_t case_index{0};  ///< index into OperatingBoxKinematics::cases
};

/// Everything one design gives.
struct DesignMetrics {
  double worst_exponent_per_s{0.0};       ///< max over the critical set of max Re λ [1/s]
  std::size_t worst_point{0};             ///< index into the critical set
  std::vector<double> exponents_per_s;    ///< per critical point [1/s]
  double peak_sensitivity{0.0};           ///< max over axes and sensitivity speeds [-]
  double min_bending_damping_ratio{0.0};  ///< NaN if the summary has no bending mode
  double kp_over_levitation{0.0};         ///< k_p / levitation limit [-]
  /// Imbalance sweep (when Criteria::imbalance): max over AMBs of the peak-current and
  /// peak-force ratios [-], NaN if the nominal loop is unstable at a box speed (no steady state).
  double max_current_ratio{0.0};
  double max_force_ratio{0.0};              ///< see max_current_ratio
  control::SynchronousSweepResult sweep{};  ///< the sweep itself (peaks per AMB, speeds)
  /// Smallest frequency separation (when Criteria::placement), kNoModeSeparation if none [-].
  double min_frequency_separation{0.0};
  control::FrequencyPlacementResult placement{};  ///< where it is
};

/// The immutable model of the study: driveline, box kinematics, levitation limit, criteria.
class PidStudyModel {
 public:
  PidStudyModel(const robust::NcvAmbDrivelineSpec& spec, const robust::OperatingBox& box,
                control::AxisControllerOptions base_controller, Criteria criteria,
                floquet::FloquetOptions floquet, const parallel::Parallelism& parallelism);

  const robust::NcvAmbDriveline& driveline() const { return *driveline_; }
  const robust::OperatingBoxKinematics& kinematics() const { return kinematics_; }
  const Criteria& criteria() const { return criteria_; }
  const floquet::FloquetOptions& floquet() const { return floquet_; }
  double levitation_limit_kp_A_m() const { return levitation_kp_; }
  /// The driveline the imbalance sweep uses (driveline() or its static-corrected twin).
  const robust::NcvAmbDriveline& imbalance_driveline() const {
    return corrected_ ? *corrected_ : *driveline_;
  }
  /// The base controller with k_p, k_d (and k_I if ki_A_m_s > 0) replaced.
  control::AxisControllerOptions Controller(double kp_A_m, double kd_A_s_m,
                                            double ki_A_m_s = -1.0) const;
  /// The operating point of a critical point.
  robust::DrivelineOperatingPoint Point(const CriticalPoint& p) const;

  /// Evaluates a design over `points` (sequentially, with the caller's workspace).
  DesignMetrics Evaluate(const control::AxisControllerOptions& controller,
                         const std::vector<CriticalPoint>& points,
                         robust::StabilityWorkspace* workspace) const;

  /// The scalar F the driver minimises, from the metrics (the same as Problem::ScalarObjective of
  /// MakeProblem's evaluations): worst/σ + w × peak sensitivity.
  double Objective(const DesignMetrics& m) const;

 private:
  std::unique_ptr<robust::NcvAmbDriveline> driveline_;
  std::unique_ptr<robust::NcvAmbDriveline> corrected_;  // imbalance basis, when asked for
  analysis::SynchronousExcitation excitation_;          // the reference imbalance
  robust::OperatingBoxKinematics kinematics_;
  control::AxisControllerOptions base_;
  Criteria criteria_;
  floquet::FloquetOptions floquet_;
  double levitation_kp_{0.0};
};

/// Design space of the study: k_p, k_d (and k_I when free), all log-scaled.
struct GainSpace {
  double kp_lower_A_m{1e3}, kp_upper_A_m{3.1623e6};
  double kd_lower_A_s_m{1.0}, kd_upper_A_s_m{1000.0};
  bool ki_free{false};
  double ki_lower_A_m_s{10.0}, ki_upper_A_m_s{1e4};
};

/// The optimisation problem over `space` on the critical set `points` (objectives: worst exponent
/// [1/s], peak sensitivity [-]; constraints: k_p / levitation limit ≥ factor, bending damping ≥
/// bound, peak sensitivity ≤ bound, and when asked for: current ratio ≤ bound, force ratio ≤
/// bound, frequency separation ≥ bound). `model` and `points` must outlive the problem. `initial`
/// holds the start-0 values (k_p, k_d[, k_I]).
optimize::Problem MakeProblem(const PidStudyModel& model, const GainSpace& space,
                              const std::vector<CriticalPoint>& points,
                              const std::vector<double>& initial);

}  // namespace design::parametric::config1_pid
