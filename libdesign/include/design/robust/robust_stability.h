#pragma once
// Robust stability of an AMB–NCV driveline over a box of uncertain operating conditions (thesis
// Ch. 4.4.1, Eq. 4.26–4.29): the Floquet verdict at every grid point, the robust stability index
// S (the stable fraction of the box), a smooth margin for optimisers (the worst Floquet exponent
// over the box) and where the worst point is; maps of S and the margin over two controller
// gains, and the nominal closed-loop modal summary (Table 4.6).
//
// Work is shared where it can be: the kinematic series of every (torque, misalignment,
// temperature) is computed once per box (OperatingBoxKinematics, independent of the controller
// and of speed); a verdict-only evaluation stops at the first unstable point, trying first the
// point that made the previous design unstable; maps run designs in parallel, one workspace per
// thread, with results independent of the thread count.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "design/parallel/executor.h"
#include "design/robust/ncv_amb_driveline.h"

namespace design::robust {

/// The uncertainty box as a grid (Eq. 4.26; Table 4.4 by default through DefaultBox).
struct OperatingBox {
  std::vector<double> speeds_rad_s{};       ///< Ω_0 grid, ascending, ≥ 0
  std::vector<double> torques_N_m{};        ///< T_L grid, ascending
  std::vector<double> misalignments_rad{};  ///< overall θ grid, ascending, ≥ 0
  /// Plane of the overall misalignment: θ_v = θ cos(angle), θ_w = θ sin(angle) (0: the
  /// vertical-plane case of Eq. 4.3) [rad].
  double misalignment_plane_rad{0.0};
  std::vector<double> temperature_deviations_K{0.0};  ///< ΔT grid, ascending

  /// Number of grid points.
  std::size_t size() const {
    return speeds_rad_s.size() * torques_N_m.size() * misalignments_rad.size() *
           temperature_deviations_K.size();
  }
  /// Number of (torque, misalignment, temperature) combinations (kinematic cases).
  std::size_t num_cases() const {
    return torques_N_m.size() * misalignments_rad.size() * temperature_deviations_K.size();
  }
  /// Point `index`: speed varies fastest, then torque, misalignment, temperature.
  DrivelineOperatingPoint Point(std::size_t index) const;
  /// Kinematic case of point `index` (index / number of speeds).
  std::size_t CaseOf(std::size_t index) const { return index / speeds_rad_s.size(); }
  /// Integration weight of point `index` for S (product of trapezoid weights per axis,
  /// normalised to sum 1; an axis of one value has weight 1).
  double Weight(std::size_t index) const;
  /// Checks every axis is non-empty, finite and ascending; speeds and misalignments ≥ 0.
  bool IsValid(std::string* error) const;
};

/// Table 4.4 (0–5000 RPM, 0–2500 N·m, 0–8°, vertical plane) with the given resolution
/// (counts ≥ 1; a count of 1 takes the lower bound).
OperatingBox DefaultBox(int num_speeds, int num_torques, int num_misalignments);

/// Options of RefineSpeedsAtCombinations.
struct SpeedRefinementOptions {
  int max_order{1};  ///< k of 2kΩ = ω_i ± ω_j (orders of the 2Ω harmonics), ≥ 1
  /// Modes with damping ratio above this are not followed (their zones are wide and shallow).
  double max_damping_ratio{0.1};
  /// Points inserted at each crossing: the crossing and ± this fraction of its speed [-].
  double relative_offset{0.002};
  /// Crossings below this fraction of the top speed are not refined (at Ω → 0 the period
  /// grows without bound and the zero-speed point is the frozen-angle case anyway) [-].
  double min_speed_fraction{0.02};
  /// Inserted points closer than this fraction of their speed to the point below them are
  /// merged; every base speed is kept, however close (the grid the caller gave is never thinned)
  /// [-].
  double merge_fraction{0.005};
  bool IsValid(std::string* error) const;
};

/// The speed grid `base` refined around the combination speeds of the nominal closed loop
/// (zero torque and misalignment) under `feedback`: wherever 2kΩ − (ω_i ± ω_j)(Ω) changes sign
/// between grid speeds (ω from the closed-loop eigenvalues at each base speed), the crossing
/// (linear interpolation) and two points around it are added (merged per options.merge_fraction;
/// every speed of `base` is kept). Zones are born at these speeds with zero width, so a uniform
/// grid misses them at small misalignment.
std::vector<double> RefineSpeedsAtCombinations(const NcvAmbDriveline& driveline,
                                               const control::AmbFeedback& feedback,
                                               const std::vector<double>& base,
                                               const SpeedRefinementOptions& options = {});

/// The speed grid `base` refined at the forced resonances of the nominal closed loop (zero
/// torque and misalignment) under `feedback`: wherever kΩ − ω_i(Ω) changes sign between grid
/// speeds, k = 1..num_harmonics (the orders of the imbalance and NCV forcing the MHAVC acts on,
/// ω_i from the closed-loop eigenvalues at each base speed, modes up to
/// options.max_damping_ratio), the crossing (linear interpolation) and two points ± options.
/// relative_offset around it are added, merged and kept within the range of `base` as
/// RefineSpeedsAtCombinations does. A lightly damped resonance is narrower than a practical grid
/// (2ζ relative), so the steady forced levels of a box (the AVC evaluators') can step over it.
std::vector<double> RefineSpeedsAtResonances(const NcvAmbDriveline& driveline,
                                             const control::AmbFeedback& feedback,
                                             const std::vector<double>& base, int num_harmonics,
                                             const SpeedRefinementOptions& options = {});

/// The kinematic series of every case of a box (design- and speed-independent).
struct OperatingBoxKinematics {
  OperatingBox box{};
  std::vector<NcvDrivelineKinematics> cases{};  ///< index = OperatingBox::CaseOf
};

/// Computes the kinematics of every case of `box`, in parallel.
OperatingBoxKinematics ComputeBoxKinematics(const NcvAmbDriveline& driveline,
                                            const OperatingBox& box,
                                            const parallel::Parallelism& parallelism = {});

/// The box of `kinematics` with its speed axis refined at the combination speeds of this
/// design's own nominal closed loop (RefineSpeedsAtCombinations of `base_speeds_rad_s` under
/// `feedback`); the kinematic cases do not depend on speed and are shared. Zones are born at a
/// design's combination speeds, so a box refined for another design can step over them.
/// `base_speeds_rad_s` empty: `kinematics` unchanged.
OperatingBoxKinematics DesignBoxKinematics(const NcvAmbDriveline& driveline,
                                           const control::AmbFeedback& feedback,
                                           const OperatingBoxKinematics& kinematics,
                                           const std::vector<double>& base_speeds_rad_s,
                                           const SpeedRefinementOptions& options = {});

/// The point of `box` in kinematic case `case_index` at the speed nearest to `speed_rad_s`.
std::size_t NearestPointInCase(const OperatingBox& box, std::size_t case_index, double speed_rad_s);

/// The point of `to` in the same (torque, misalignment, temperature) case as point `index` of
/// `from`, at the nearest speed (the boxes share their case axes); -1 if `index` is out of range.
std::size_t CorrespondingPoint(const OperatingBox& from, std::size_t index, const OperatingBox& to);

/// Options of EvaluateRobustStability.
struct RobustStabilityOptions {
  floquet::FloquetOptions floquet{};  ///< per point
  /// Stop at the first unstable (or marginal) point: the verdict is then exact, S and the margin
  /// are not (RobustStabilityResult::complete = false).
  bool stop_at_first_unstable{false};
  /// Box point tried first when stopping early (e.g. the one that broke a neighbouring design);
  /// out of range: none.
  std::size_t first_point_hint{static_cast<std::size_t>(-1)};
  /// Verdicts first, margin to full accuracy only where it can be the worst: every point's
  /// Floquet analysis stops once its verdict is settled (FloquetOptions::decide_verdict_early);
  /// then the points that stopped early and whose exponent could be the largest
  /// (e + 2δ ≥ max over points of e − 2δ, δ the point's error estimate, the bound tightened as
  /// recomputed values come in) are recomputed with `floquet` as given. S, every verdict, the
  /// worst exponent and the worst point are then those of the full computation (a settled
  /// verdict does not change with refinement; the worst point is recomputed with the same
  /// options); `exponents_per_s` elsewhere carries only the early estimates' accuracy (well
  /// inside 1/10 of |ρ − 1| per point). 1.6–2.7× cheaper per design on the Configuration I boxes
  /// (docs/performance.md). For maps of S and the margin; off for per-point exponent tables.
  bool decide_verdicts_first{false};
  bool IsValid(std::string* error) const;
};

/// Robust stability of one design over a box.
struct RobustStabilityResult {
  bool complete{false};           ///< every point was evaluated
  bool robustly_stable{false};    ///< every point is stable (exact also when stopped early)
  std::size_t evaluated{0};       ///< points evaluated
  std::size_t unstable_count{0};  ///< unstable or marginal points among them
  /// S of Eq. 4.29: the weighted stable fraction of the box (NaN if not complete) [-].
  double index{0.0};
  /// The smooth margin: max over the evaluated points of max Re λ [1/s] (< 0: robustly stable).
  double worst_exponent_per_s{0.0};
  std::size_t worst_point{0};  ///< box index of the worst point
  /// Lowest box index of an unstable (or marginal) point found, or -1.
  std::size_t first_unstable_point{static_cast<std::size_t>(-1)};
  /// Per box point: max Re λ (NaN where not evaluated) [1/s].
  std::vector<double> exponents_per_s{};
  int unconverged{0};  ///< points whose Floquet computation missed its tolerance
  /// decide_verdicts_first: points recomputed to full accuracy as worst-point candidates.
  std::size_t recomputed{0};
};

/// Aggregates one design's per-point results over `box` (Eq. 4.29), in box-index order:
/// `exponents_per_s[i]` is max Re λ at point i (NaN where not evaluated) and `stable[i]` whether
/// its verdict was kStable (a marginal point is not). Fills every field but `unconverged`;
/// `index` is NaN unless every point was evaluated. Used by the evaluators below and by studies
/// that evaluate the points themselves (one journaled sweep point per operating point).
RobustStabilityResult SummarizeRobustStability(const OperatingBox& box,
                                               std::vector<double> exponents_per_s,
                                               const std::vector<bool>& stable);

/// Evaluates `feedback` over the box (sequentially; parallelism is over designs or points by the
/// callers). Throws InputError on invalid options.
RobustStabilityResult EvaluateRobustStability(const NcvAmbDriveline& driveline,
                                              const OperatingBoxKinematics& kinematics,
                                              const control::AmbFeedback& feedback,
                                              const RobustStabilityOptions& options,
                                              StabilityWorkspace* workspace);

/// One box point's Floquet evaluation as EvaluateRobustStability asks for it: point `index` of
/// the box with `options`; `pass` 0 for the first evaluation of the point, 1 when a point
/// decided early is recomputed to full accuracy as a worst-point candidate
/// (decide_verdicts_first). A pure function of (index, pass) for the results to be.
using BoxPointEvaluator = std::function<PointStability(std::size_t index, int pass,
                                                       const floquet::FloquetOptions& options)>;

/// EvaluateRobustStability with every point evaluation done by `evaluate` (e.g. through a
/// journal that saves each one, so that an interrupted design resumes where it stopped): the
/// same points in the same order as the overload above, which is this one with
/// EvaluatePointStability of the driveline's plant.
RobustStabilityResult EvaluateRobustStability(const OperatingBox& box,
                                              const RobustStabilityOptions& options,
                                              const BoxPointEvaluator& evaluate);

/// The same over the box's points in parallel (complete evaluation; identical for any thread
/// count).
RobustStabilityResult EvaluateRobustStabilityParallel(const NcvAmbDriveline& driveline,
                                                      const OperatingBoxKinematics& kinematics,
                                                      const control::AmbFeedback& feedback,
                                                      const floquet::FloquetOptions& options,
                                                      const parallel::Parallelism& parallelism);

/// A map over (k_p, k_d) at fixed k_I and fixed other chain elements (Fig. 4.3).
struct GainMapOptions {
  std::vector<double> kp_A_m{};                 ///< rows
  std::vector<double> kd_A_s_m{};               ///< columns
  control::AxisControllerOptions controller{};  ///< k_I and filters; k_p, k_d replaced
  /// Verdict only (stops each design at its first unstable point): S and the margin are then
  /// only filled for robustly stable designs (S = 1) and NaN elsewhere. Either way every design
  /// is evaluated with RobustStabilityOptions::decide_verdicts_first, so S and the margin equal
  /// the brute-force values.
  bool verdict_only{false};
  /// Box point every design tries first when verdict_only (e.g. the worst point of a reference
  /// design); the same for every design, so the cost per design is independent of the thread
  /// count. Out of range: none.
  std::size_t first_point_hint{static_cast<std::size_t>(-1)};
  floquet::FloquetOptions floquet{};  ///< per point
  /// Non-empty: every design is judged over its own box, these speeds refined at its own
  /// combination speeds (DesignBoxKinematics; the hint is carried over by CorrespondingPoint).
  /// Empty: every design over the box of the kinematics as given.
  std::vector<double> refine_base_speeds_rad_s{};
  bool IsValid(std::string* error) const;
};

/// Result of ComputeGainMap: row-major kp × kd matrices.
struct GainMapResult {
  Eigen::MatrixXd index;                 ///< S per design (NaN when not computed)
  Eigen::MatrixXd worst_exponent_per_s;  ///< margin per design (NaN when not computed)
  Eigen::MatrixXi robust;                ///< 1 if S = 1 (every point stable)
  Eigen::MatrixXi points_evaluated;      ///< Floquet analyses spent per design
  double levitation_limit_kp_A_m{0.0};   ///< from the static stiffness at Ω = 0
};

/// Computes the map, designs in parallel. Designs with k_p below the levitation limit are
/// unstable at every point (the static stiffness is indefinite); they are evaluated like any
/// other design (with verdict_only they stop at their first point), and
/// levitation_limit_kp_A_m lets the caller mark them.
GainMapResult ComputeGainMap(const NcvAmbDriveline& driveline,
                             const OperatingBoxKinematics& kinematics,
                             const GainMapOptions& options,
                             const parallel::Parallelism& parallelism = {});

/// Options of TraceRobustRegion.
struct RobustRegionOptions {
  std::vector<double> kp_A_m{};  ///< the k_p rows to trace, > 0
  double kd_min_A_s_m{1.0};      ///< k_d search interval, 0 < min < max
  double kd_max_A_s_m{1000.0};   ///< see kd_min_A_s_m
  int coarse_points{9};          ///< log-spaced k_d probes per row before bisection, ≥ 2
  /// Bisect each verdict change until kd_hi / kd_lo ≤ 1 + this [-], > 0.
  double kd_relative_tolerance{0.02};
  control::AxisControllerOptions controller{};  ///< k_I and filters; k_p, k_d replaced
  /// Per point; decide_verdict_early is always on here (only verdicts are asked).
  floquet::FloquetOptions floquet{};
  /// As GainMapOptions::refine_base_speeds_rad_s: non-empty, every probed design over its own
  /// refined box.
  std::vector<double> refine_base_speeds_rad_s{};
  bool IsValid(std::string* error) const;
};

/// The robust k_d intervals (S = 1) of one k_p row.
struct RobustRow {
  double kp_A_m{0.0};
  /// Disjoint [lo, hi] intervals of k_d where every box point is stable; each end is the
  /// robust side of a bracket of relative width ≤ kd_relative_tolerance (or the search bound).
  std::vector<std::pair<double, double>> kd_intervals_A_s_m{};
  int designs_evaluated{0};         ///< robust-stability evaluations (probes + bisection)
  std::size_t points_evaluated{0};  ///< Floquet analyses spent on the row
};

/// Traces the boundary of the robust region along k_d for each k_p row: verdict-only probes on
/// a log grid, then bisection of every verdict change (each probe stops at its first unstable
/// point, trying first the point that broke the previous probe). Assumes the robust set of a
/// row is resolved by the coarse grid (a robust island narrower than one coarse step is
/// missed). Rows run in parallel; results are independent of the thread count.
std::vector<RobustRow> TraceRobustRegion(const NcvAmbDriveline& driveline,
                                         const OperatingBoxKinematics& kinematics,
                                         const RobustRegionOptions& options,
                                         const parallel::Parallelism& parallelism = {});

/// One row of the nominal modal summary (Table 4.6).
struct NominalMode {
  /// "bending" (a y–z pair at Ω = 0, listed once), "torsion" or "axial" (by the basis
  /// modes' energy fractions, NcvAmbDriveline::basis_mode_kinds)
  std::string kind;
  double frequency_hz{0.0};   ///< damped frequency |Im λ|/2π
  double damping_ratio{0.0};  ///< −Re λ/|λ|
};

/// The nominal closed loop (Ω = 0, no torque or misalignment) under `feedback`: torsion and
/// axial modes (of the torsion and axial basis modes, which the AMBs do not see at zero
/// misalignment) and underdamped bending modes of the closed loop on the lateral basis modes,
/// each kind ascending (axial, bending, torsion); overdamped and controller poles are left out.
std::vector<NominalMode> NominalModalSummary(const NcvAmbDriveline& driveline,
                                             const control::AmbFeedback& feedback);

/// The floor a robust margin cannot go below by the AMB feedback: the largest Re λ = −ζω of the
/// nominal torsion modes of `modes` (NominalModalSummary), which the AMBs do not see without
/// misalignment (Configuration I: the torsion mode on the load inertia, −0.0501 s⁻¹). A worst
/// Floquet exponent at this value measures that mode's damping, not the design. −inf if there is
/// no torsion mode [1/s].
double TorsionDecayFloor(const std::vector<NominalMode>& modes);

/// The least-damped bending mode of a nominal modal summary and what the feedback does to it.
struct BendingDampingFloor {
  bool found{false};          ///< an underdamped bending mode exists
  double frequency_hz{0.0};   ///< its damped frequency under the design's feedback [Hz]
  double damping_ratio{0.0};  ///< its damping ratio: the summary's minimum over bending modes
  /// The same mode's damping ratio (the bending mode nearest in frequency, within 20 %; none
  /// there counts as 1, overdamped) with every gain of the feedback scaled by 1/gain_scale and
  /// by gain_scale: the range the gains can move it.
  double scaled_min_ratio{0.0};
  double scaled_max_ratio{0.0};
  double gain_scale{2.0};
  /// The gains move the mode's damping by less than `tolerance` (relative) over the scaling:
  /// the minimum is a floor of the structure (material damping of a mode the AMBs hardly
  /// touch), not a property of the design.
  bool AtFloor(double tolerance = 0.05) const;
};

/// BendingDampingFloor of `modes` (the design's summary), with `scaled(s)` the summary of the
/// same driveline under the feedback with its gains scaled by s (called for 1/gain_scale and
/// gain_scale).
BendingDampingFloor FindBendingDampingFloor(
    const std::vector<NominalMode>& modes,
    const std::function<std::vector<NominalMode>(double scale)>& scaled, double gain_scale = 2.0);

}  // namespace design::robust
