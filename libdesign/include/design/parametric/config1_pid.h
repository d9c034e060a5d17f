#pragma once
// The Configuration I PID design problem (thesis Ch. 4.4): the per-design evaluation — the worst
// Floquet exponent over a set of critical operating points of the AMB-NCV driveline, and the
// nominal constraints (levitation, bending damping, ISO 14839-3 sensitivity, AMB current and
// force at a reference imbalance, frequency placement), which the study reports — and the
// problem as the design layer states it (MakeDesignProblem: named variables, evaluators and
// settings). The `pid_optimization` study kind reads its input into these and runs the robust
// driver (robust_design.h: optimise over the critical set, verify over the full box, grow the
// set) on the design-layer problem, as `design_optimization` does.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "design/optimize/problem.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/design_variables.h"
#include "design/parametric/evaluators.h"
#include "design/parametric/robust_design.h"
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

  /// Critical points that move with the design: when non-empty (the box's base speeds), each
  /// evaluation refines these speeds at the design's own combination speeds (as its full-box
  /// verification does, robust::RefineSpeedsAtCombinations) and moves every critical point that
  /// is not a base speed to the design's nearest refined speed that is not a base speed either,
  /// when that is within track_fraction. A zone
  /// of the periodic system is born at a design's combination speed and is ~0.2 % wide, so a
  /// point refined for another design (other gains, other AMB positions) can miss it; empty:
  /// the points stay where they are (the PID study's default).
  std::vector<double> tracked_base_speeds_rad_s{};
  double track_fraction{0.05};  ///< largest relative move of a tracked point [-]

  /// Frequency placement of the nominal modes ([frequency_placement]): reported when set.
  bool placement{false};
  control::FrequencyPlacementOptions placement_options{};  ///< band, orders, cap, damping
  /// Constraint: smallest relative separation ≥ bound [-]; ≤ 0: not a constraint.
  double min_frequency_separation{0.0};
};

/// One operating point of the critical set: a speed and a kinematic case of the box (the case
/// indexes OperatingBoxKinematics::cases).
using CriticalPoint = GridPoint;

/// Everything one design gives.
struct DesignMetrics {
  double worst_exponent_per_s{0.0};       ///< max over the critical set of max Re λ [1/s]
  std::size_t worst_point{0};             ///< index into the critical set
  std::vector<double> exponents_per_s;    ///< per critical point [1/s]
  std::vector<double> speeds_rad_s;       ///< per critical point, after tracking [rad/s]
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

/// The parts of the study's model that depend on where the AMBs are: the reduced driveline (and
/// its static-corrected twin for the imbalance), the reference excitation on its FE model, the
/// box kinematics and the levitation limit. Immutable.
struct PlacedDriveline {
  std::unique_ptr<robust::NcvAmbDriveline> driveline;
  std::unique_ptr<robust::NcvAmbDriveline> corrected;  ///< imbalance basis, when asked for
  analysis::SynchronousExcitation excitation{};        ///< the reference imbalance
  robust::OperatingBoxKinematics kinematics{};
  double levitation_kp_A_m{0.0};

  /// The driveline the imbalance sweep uses (driveline or its static-corrected twin).
  const robust::NcvAmbDriveline& imbalance_driveline() const {
    return corrected ? *corrected : *driveline;
  }
  /// The AMB actuator-plane positions [m], in the spec's AMB order.
  std::vector<double> amb_positions_m() const;
};

/// The immutable model of the study: driveline, box kinematics, levitation limit, criteria, at
/// the baseline AMB placement, and the same at any other placement (Place).
class PidStudyModel {
 public:
  PidStudyModel(const robust::NcvAmbDrivelineSpec& spec, const robust::OperatingBox& box,
                control::AxisControllerOptions base_controller, Criteria criteria,
                floquet::FloquetOptions floquet, const parallel::Parallelism& parallelism);

  /// The baseline placement (the spec's AMB positions).
  const PlacedDriveline& baseline() const { return base_; }
  const robust::NcvAmbDriveline& driveline() const { return *base_.driveline; }
  const robust::OperatingBox& box() const { return box_; }  ///< the base box (not refined)
  /// The chain of every AMB; the design's gains replace its k_p, k_d (and k_I).
  const control::AxisControllerOptions& base_controller() const { return base_controller_; }
  const robust::OperatingBoxKinematics& kinematics() const { return base_.kinematics; }
  const Criteria& criteria() const { return criteria_; }
  const floquet::FloquetOptions& floquet() const { return floquet_; }
  double levitation_limit_kp_A_m() const { return base_.levitation_kp_A_m; }
  /// The driveline the imbalance sweep uses (driveline() or its static-corrected twin).
  const robust::NcvAmbDriveline& imbalance_driveline() const { return base_.imbalance_driveline(); }
  /// The model with AMB k's actuator plane at positions_m[k] (same segments; the FE mesh gets
  /// nodes there, the modal basis, kinematics and levitation limit are recomputed). The basis
  /// keeps the spec's N modes, or N + 1 where N would split a pair of repeated frequencies (the
  /// mode order changes with the placement). Throws InputError if a plane leaves its segment.
  /// Sequential (called inside optimiser threads).
  std::unique_ptr<PlacedDriveline> Place(const std::vector<double>& positions_m) const;
  /// The base controller with k_p, k_d (and k_I if ki_A_m_s > 0) replaced.
  control::AxisControllerOptions Controller(double kp_A_m, double kd_A_s_m,
                                            double ki_A_m_s = -1.0) const;
  /// The operating point of a critical point (the cases are the same at every placement).
  robust::DrivelineOperatingPoint Point(const CriticalPoint& p) const;

  /// Evaluates a design over `points` (sequentially, with the caller's workspace), at the
  /// baseline placement or at `placed`.
  DesignMetrics Evaluate(const control::AxisControllerOptions& controller,
                         const std::vector<CriticalPoint>& points,
                         robust::StabilityWorkspace* workspace) const;
  DesignMetrics Evaluate(const PlacedDriveline& placed,
                         const control::AxisControllerOptions& controller,
                         const std::vector<CriticalPoint>& points,
                         robust::StabilityWorkspace* workspace) const;

  /// The scalar F the driver minimises, from the metrics (the same as Problem::ScalarObjective of
  /// MakeDesignProblem's critical-set evaluations): worst/σ + w × peak sensitivity.
  double Objective(const DesignMetrics& m) const;

 private:
  PlacedDriveline Build(const robust::NcvAmbDrivelineSpec& spec,
                        const parallel::Parallelism& parallelism) const;

  robust::NcvAmbDrivelineSpec spec_;
  robust::OperatingBox box_;
  control::AxisControllerOptions base_controller_;
  Criteria criteria_;
  floquet::FloquetOptions floquet_;
  PlacedDriveline base_;
};

/// A free AMB position: the actuator plane of AMB `amb` (index into the spec's AMBs) moves
/// along its segment within [lower_m, upper_m] (global axial coordinate) [m].
struct AmbPositionRange {
  std::size_t amb{0};
  double lower_m{0.0};
  double upper_m{0.0};
};

/// Design space of the study: k_p, k_d (and k_I when free), all log-scaled, then the free AMB
/// positions (linear), in the order of amb_positions.
struct GainSpace {
  double kp_lower_A_m{1e3}, kp_upper_A_m{3.1623e6};
  double kd_lower_A_s_m{1.0}, kd_upper_A_s_m{1000.0};
  bool ki_free{false};
  double ki_lower_A_m_s{10.0}, ki_upper_A_m_s{1e4};
  std::vector<AmbPositionRange> amb_positions{};
  /// Spacing the free AMBs keep from joints, supports and each other (the constraint
  /// amb_placement_clearance_m ≥ 0 when positions are free).
  PlacementLimits placement{};

  /// Number of gain variables (2 or 3); the positions follow them in a design vector.
  std::size_t num_gains() const { return ki_free ? 3 : 2; }
  /// The AMB positions of design vector `x` applied to `baseline` (all AMBs, spec order).
  std::vector<double> Positions(const std::vector<double>& baseline,
                                const std::vector<double>& x) const;
};

/// The smallest AMB clearance of a placement of `spec`'s AMBs (AmbPlacementClearance) [m].
double PlacementClearance(const robust::NcvAmbDrivelineSpec& spec,
                          const std::vector<double>& positions_m, const PlacementLimits& limits);

/// The study's problem in the design layer (design_problem.h), the one `design_optimization`
/// solves from studies/design/config1_pid.toml: the baseline is the model's driveline
/// (DrivelineFromNcvSpec of its spec) under its base controller; the variables k_p, k_d (and k_I
/// when free), log-scaled, then the free AMB positions, linear ("kp", "kd", "ki",
/// "<AMB>_position"), with `initial` as their start-0 values; the objective
/// worst_floquet_exponent_per_s (scale Criteria::exponent_scale_per_s) plus
/// tie_break_weight × ncv_peak_sensitivity; the constraints ncv_levitation_ratio ≥ factor,
/// ncv_min_bending_damping_ratio ≥ bound, ncv_peak_sensitivity ≤ bound and, when asked for,
/// ncv_max_amb_current_ratio ≤, ncv_max_amb_force_ratio ≤, ncv_min_frequency_separation ≥ their
/// bounds and, with free positions, amb_placement_clearance_m ≥ 0 (a placement that violates it
/// is not built: DesignProblem::refuse_misplaced_ambs); the settings carry the box (refined per
/// design when `refine_speeds`), the Floquet options, the tracked critical points, the
/// sensitivity grid, the imbalance and the frequency placement. Its critical-set evaluations
/// (MakeCriticalSetProblem) equal the study's own model (PidStudyModel::Evaluate) bit for bit:
/// the shipped studies' optimiser histories are identical to those of the study's former
/// problem, evaluation for evaluation (docs/validation/design.md).
DesignProblem MakeDesignProblem(const PidStudyModel& model, const GainSpace& space,
                                const std::vector<double>& initial, bool refine_speeds);

}  // namespace design::parametric::config1_pid
