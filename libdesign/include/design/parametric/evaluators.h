#pragma once
// Evaluators by name: functions of a design (and the shared settings, which carry the
// uncertainty grid's axes) returning one number with a status. Each can be a study's objective
// or a constraint with a bound; a study file names them, so new capabilities (AVC convergence,
// RMS vibration and current, temperature margins) plug in by registering one more.
//
//   const EvaluatorRegistry registry = BuiltinEvaluators();
//   const EvaluatorValue m = registry.Get("shaft_mass_kg").evaluate(design, settings);
//
// Every evaluator is deterministic and keeps no state, so a driver may call it from any thread.

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "design/control/frequency_placement.h"
#include "design/control/synchronous_response.h"
#include "design/floquet/floquet.h"
#include "design/parametric/design_variables.h"
#include "design/parametric/robust_design.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_box.h"
#include "design/robust/robust_stability.h"
#include "design/section/torsional_buckling.h"

namespace design::parametric {

/// Frequency separation reported when no mode qualifies (FrequencyPlacementResult: +inf) [-].
inline constexpr double kNoModeSeparation = 100.0;

/// One axis of relative perturbations of a model parameter: a name of model_parameters.h (a
/// relative one: "amb_gap", "load_inertia", ...) and the values δ of p = p₀ (1 + δ) (ascending,
/// finite, > −1; 0 is the design itself), weighted like the other axes (trapezoid, Eq. 4.29).
struct ParameterAxis {
  std::string parameter;
  std::vector<double> relative{0.0};
};

/// The uncertainty box of the Floquet evaluators (robust_stability_index,
/// worst_floquet_exponent_per_s; thesis Eq. 4.26–4.29).
struct RobustStabilitySettings {
  /// Speed, load torque and misalignment axes and the misalignment plane. Its temperature axis
  /// must be {0}: temperature is EvaluatorSettings::temperature_deviations_K, with one reduced
  /// model per value (the materials at that δT). Empty speeds: the Floquet evaluators refuse.
  robust::OperatingBox box{};
  /// Refine each design's speed axis at its own nominal combination speeds
  /// (robust::DesignBoxKinematics), as the Configuration I studies do: zones are born there
  /// with zero width, so a uniform grid steps over them at small misalignment.
  bool refine_speeds{true};
  robust::SpeedRefinementOptions refinement{};  ///< see refine_speeds
  floquet::FloquetOptions floquet{};            ///< per operating point
  /// Critical points that follow the design (with refine_speeds): the per-point form of the
  /// Floquet evaluators (GridEvaluator::at_points) moves every point whose speed is not a base
  /// speed of the box to the design's own nearest refined speed that is not a base speed
  /// either, when that is within track_fraction of it (relative). A zone is born at a design's
  /// combination speed and is ~0.2 % wide, so a point refined for another design (other gains,
  /// other AMB positions) can miss it. Points of the design's own grid do not move, so a
  /// verification is the same with or without tracking.
  bool track_critical_points{false};
  double track_fraction{0.05};  ///< largest relative move of a tracked point [-], in (0, 0.5]
};

/// The time-domain check of the AVC evaluators (EvaluatorSettings::avc_time_domain): instead of
/// the harmonic balance's worst over the box, the avc_* evaluators simulate the box's worst
/// points in the time domain and report the simulated level there.
///
/// Which points: per evaluator, the `worst_points` points of the box (every model of the grid)
/// whose continuous harmonic-balance value of that criterion is largest (ties by box order).
/// Each is simulated (robust::SimulateConvergedAvc): the model and operating point of that box
/// point under the design's PID chain (analog feedback), started on the PID orbit, the MHAVC
/// sampled at sample_rate_Hz with a zero-order hold and updated every update_period_s from
/// start_s, `updates` updates, no measurement noise; T̂, n_h and the truncation as the box
/// evaluators' (settings.avc). The value is the largest simulated level over those points,
/// measured over the final estimator window (the last N_p revolutions of the run, which ends one
/// update period after the last update, so the window sees that update's input; N_p = the most
/// whole revolutions that fit in half an update period): the n_h-harmonic levels of the simulated
/// sensor displacement, coil control current and AMB force — the same definitions as the box's
/// (AvcPoint), so avc_worst_rms_vibration_m, avc_worst_rms_current_A, avc_worst_peak_current_A,
/// avc_worst_peak_force_ratio and the coil-drive evaluators compare one to one. A run whose last
/// input step or last window change exceeds convergence_tolerance fails the value with the
/// reason. avc_robust_convergence (σ, a property of the update map, not a level) is not
/// simulated: it fails under these settings.
///
/// The expected difference: the box evaluators take the continuous MHAVC input; the simulated
/// loop holds it over each sample, which delays harmonic k by half a sample and droops it by
/// sinc(kΩT_s/2) (robust::ZeroOrderHoldMap). The simulation agrees with the harmonic balance
/// WITH the hold to the sampled estimator's leakage (its window is a whole number of samples,
/// not exactly N_p revolutions): ~1e-4 of the PID-alone level, so a level the MHAVC cancels
/// 1000-fold is ~10 % off while the currents and forces agree to ~1e-4; it differs from the
/// continuous balance by the hold's effect (0.4–2.3 % at 10 kHz on the Configuration I control
/// front, enough to put its RMS-current levels 0.6–1.9 % over their bounds; at 1 kHz the hold
/// moves ρ of the 9.2 A design from 0.05 to 0.43; docs/validation/design.md). The message gives
/// both predictions and the PID-alone level beside the value.
struct AvcTimeDomainSettings {
  bool enabled{false};             ///< simulate (true) or take the harmonic balance (false)
  int worst_points{1};             ///< simulated points per evaluator, ≥ 1
  double sample_rate_Hz{10000.0};  ///< f_s of the sampled MHAVC [Hz], > 0
  double start_s{2.0};             ///< first update [s], ≥ 0 (the run starts on the PID orbit)
  double update_period_s{1.0};     ///< T_update [s], > 0
  int updates{14};                 ///< MHAVC updates simulated, ≥ 2 (the run: start + N T_u)
  /// Largest relative last input step and last window change of a converged run [-], > 0.
  double convergence_tolerance{1e-3};
  bool saturation{false};  ///< clip coil currents (then the run is not the linear loop's)
  bool contact{false};     ///< backup-bearing contact (idem)
  /// Names the bad field in `error`.
  bool IsValid(std::string* error) const;
};

/// Settings the evaluators share. Units SI.
struct EvaluatorSettings {
  /// Torque the torsional buckling safety factor is taken at [N·m], > 0 (Table 4.1: 488).
  double design_torque_N_m{488.0};
  /// Static misalignment of the AMB line against the couplings' line for the misalignment_*
  /// evaluators: the AMB stators' line tilted by the angle about x = 0 and offset, along y
  /// (robust::MisalignedStators) [rad], [m].
  double static_misalignment_angle_rad{0.0};
  double static_misalignment_offset_m{0.0};  ///< see static_misalignment_angle_rad
  /// Edge condition of the shell buckling formulas (the tube between its supports).
  section::ShellEdgeCondition buckling_edges{section::ShellEdgeCondition::kSimplySupported};
  /// Long-tube formula for laminated walls: the lower of both is the safe value (the
  /// drive-shaft formula ignores the stacking; docs/validation/materials.md).
  section::LongTubeFormula laminate_long_tube{section::LongTubeFormula::kLowerOfBoth};
  /// Long-tube formula for isotropic walls: the one that reproduces Table 4.1's 3359 N·m.
  section::LongTubeFormula isotropic_long_tube{section::LongTubeFormula::kDriveShaftDesign};
  /// The temperature axis of the uncertainty grid [K of deviation]: evaluators that depend on
  /// temperature take their worst value over it. Non-empty.
  std::vector<double> temperature_deviations_K{0.0};
  /// Relative parameter perturbations as further axes of the grid, each parameter at most
  /// once. The grid's models are every combination of a temperature and one value per axis
  /// (model m: the temperature index fastest, then the axes in order, NumModels() in all);
  /// evaluators that take the worst over temperature take it over these models, and S
  /// integrates over them with the product of each axis's trapezoid weights.
  std::vector<ParameterAxis> perturbations{};
  /// Shaft speed of the closed-loop evaluators [rad/s], ≥ 0.
  double speed_rad_s{0.0};
  /// savc_min_temperature_margin_degF: the speeds [rad/s] (each > 0; at least one) over which
  /// δT_max of the controller synthesised at speed_rad_s is taken at its smallest (a run-up
  /// envelope, thesis Fig. 5.6: 0–6000 RPM), with the transmission-zero critical speeds
  /// between the smallest and the largest added.
  std::vector<double> savc_speeds_rad_s{};
  /// Closed-loop lateral modes with a natural frequency below this are constrained [Hz], > 0.
  double damping_max_frequency_Hz{200.0};
  /// Limits of the AMB placement clearance.
  PlacementLimits placement{};

  /// peak_sensitivity (ISO 14839-3): the speeds [rad/s] (empty: speed_rad_s) and the log-spaced
  /// frequency grid [Hz] whose largest value is refined by golden-section search.
  std::vector<double> sensitivity_speeds_rad_s{};
  double sensitivity_low_Hz{1.0};
  double sensitivity_high_Hz{2000.0};  ///< see sensitivity_low_Hz
  int sensitivity_points{300};         ///< see sensitivity_low_Hz, ≥ 10
  /// max_amb_current_ratio, max_amb_force_ratio: the reference imbalance (thesis Eq. 4.5 on
  /// every rotating segment) and the speed sweep (its speeds_rad_s must be set for these two
  /// evaluators; the sweep adds critical speeds and refines peaks).
  robust::ReferenceImbalance imbalance{};
  control::SynchronousSweepOptions imbalance_sweep{};
  /// ncv_max_amb_current_ratio, ncv_max_amb_force_ratio: take the sweep on the reduced model's
  /// static-corrected twin (one static correction mode per AMB axis: the plain 20-mode basis of
  /// Configuration I is ~10 % off at the AMBs, the corrected one 1e-4) or, false, on the reduced
  /// model itself.
  bool imbalance_static_correction{true};
  /// min_frequency_separation: the operating band, the orders, the mode cap and damping limit.
  control::FrequencyPlacementOptions frequency_placement{};
  /// robust_stability_index, worst_floquet_exponent_per_s: the box and the Floquet options.
  RobustStabilitySettings robust{};
  /// The AVC evaluators (avc_robust_convergence, avc_worst_rms_vibration_m,
  /// avc_worst_rms_current_A, avc_worst_peak_current_A): the harmonic truncation, the stability
  /// check (under robust.floquet, as the Floquet evaluators: avc.harmonic.floquet is replaced)
  /// and the estimate; the box is robust.box (speeds > 0; refined per avc_refine_speeds),
  /// the disturbance `imbalance` plus the NCV forcing, the weights the design's (Design::avc;
  /// `weights` here is ignored).
  robust::AvcBoxOptions avc{};
  /// Refine the AVC evaluators' speed axis at each design's own forced resonances kΩ = ω_i,
  /// k = 1..n_h, of its nominal closed loop (robust::RefineSpeedsAtResonances with
  /// robust.refinement's damping limit, offset and merging): a lightly damped resonance between
  /// two box speeds is stepped over otherwise, and it moves with the gains and AMB positions.
  bool avc_refine_speeds{false};
  /// The AVC evaluators in the time domain at the box's worst points (off by default; a
  /// verification's settings, [pareto.verify.avc_time_domain]).
  AvcTimeDomainSettings avc_time_domain{};

  /// Names the bad field in `error`.
  bool IsValid(std::string* error) const;

  /// The number of models of the grid: temperatures × the values of every perturbation axis.
  std::size_t NumModels() const;
  /// Model m's temperature deviation [K].
  double ModelTemperature(std::size_t m) const;
  /// Model m's relative perturbation of each axis, in axis order.
  std::vector<double> ModelPerturbations(std::size_t m) const;
  /// Model m's weight in S: the product of the trapezoid weights of its temperature and of its
  /// value on each axis (the weights of all models sum to 1).
  double ModelWeight(std::size_t m) const;
  /// "dT = 10 K" and, with perturbations, ", amb_gap -5 %" per axis: for messages.
  std::string ModelLabel(std::size_t m) const;
};

/// The speeds of `refined` (a design's speed axis refined at its combination speeds) that are not
/// among `base`: the zone points the refinement added.
std::vector<double> ZoneSpeeds(const std::vector<double>& refined, const std::vector<double>& base);

/// Where a critical point at `speed` is evaluated when critical points follow the design
/// (RobustStabilitySettings::track_critical_points): a speed off `base` moves to the nearest of
/// `zones` (ZoneSpeeds of the design) when that is within `fraction` of it, relative; otherwise,
/// and for a base speed, it stays.
double TrackedSpeed(double speed, const std::vector<double>& base, const std::vector<double>& zones,
                    double fraction);

/// `design` with model m's parameter perturbations applied (EvaluatorSettings::perturbations;
/// the temperature is applied where the model is built); with perturbations, the reduced NCV
/// model keeps whole pairs of repeated frequencies (N + 1 modes where N would split one, as for
/// a moved AMB). Throws InputError for a parameter the design does not have
/// (FindModelParameter) or one perturbed absolutely (a U-joint phase).
Design PerturbedDesign(const Design& design, const EvaluatorSettings& settings, std::size_t m);

/// One evaluator's answer.
struct EvaluatorValue {
  double value{std::numeric_limits<double>::quiet_NaN()};  ///< in the evaluator's unit
  bool ok{false};       ///< false: `value` is NaN and `message` says why
  std::string message;  ///< where the value comes from (e.g. the governing segment or mode)
};

/// What a grid evaluator may keep between calls, one per thread (the mutable Data beside an
/// immutable model): e.g. the reduced models at every temperature, which depend on the design's
/// structure but not on its controller. Evaluators subclass it.
class GridCache {
 public:
  virtual ~GridCache() = default;
};

/// Per-thread workspace of a grid evaluator. The caller sets `structure` to the values of the
/// design's structural variables (IsStructural) before each call; an evaluator reuses `cache`
/// while `structure` equals the `cached_structure` it was built for, and rebuilds it otherwise.
struct GridWorkspace {
  std::vector<double> structure{};  ///< set by the caller
  /// Every variable's value (set by the caller; empty: nothing is kept per design): the key
  /// under which the box evaluators keep the last design's box results, so that a problem
  /// naming S and the worst exponent, or several AVC evaluators, evaluates the box once.
  std::vector<double> design{};
  std::vector<double> cached_structure{};  ///< set by the evaluator with `cache`
  std::unique_ptr<GridCache> cache{};      ///< the evaluator's; null: nothing cached
  /// True if `cache` was built for `structure` (and is not null).
  bool Holds() const { return cache && structure == cached_structure; }
};

/// The per-point form of an evaluator whose value is the worst (largest) of a function g(x, p)
/// over the points p of the design's uncertainty grid, for the robust driver (robust_design.h):
/// it optimises over a critical set of points and verifies over the full grid. Both functions
/// must agree with the evaluator: max of over_grid's values = the evaluator's value, and
/// at_points at a grid point = over_grid's value there.
struct GridEvaluator {
  /// g at `points` (points of the design's grid, as over_grid returns them), in order; NaN
  /// where the point fails. `workspace` may be null (nothing reused).
  std::function<std::vector<double>(const Design&, const EvaluatorSettings&,
                                    const std::vector<GridPoint>&, GridWorkspace*)>
      at_points{};
  /// Every point of the design's grid with its value, and the worst.
  std::function<GridVerification(const Design&, const EvaluatorSettings&,
                                 const parallel::Parallelism&)>
      over_grid{};
  /// The points of the design's grid, as over_grid returns them, without evaluating g (so that
  /// a caller can evaluate them with at_points elsewhere: a journalled sweep, other MPI ranks).
  /// May be empty.
  std::function<std::vector<GridPoint>(const Design&, const EvaluatorSettings&)> points{};
  /// True if at_points and over_grid are set.
  bool available() const { return at_points && over_grid; }
};

/// A named evaluator.
struct EvaluatorInfo {
  std::string name;         ///< unique, as written in study files ("shaft_mass_kg")
  std::string unit;         ///< SI unit of the value, for reports
  std::string description;  ///< one line: what it measures and from which model
  std::function<EvaluatorValue(const Design&, const EvaluatorSettings&)> evaluate;
  /// The same with the calling thread's workspace, for evaluators whose models can be reused
  /// across designs of one structure (empty: `evaluate` is used). Drivers that keep a
  /// GridWorkspace per thread call this one; the value must equal `evaluate`'s.
  std::function<EvaluatorValue(const Design&, const EvaluatorSettings&, GridWorkspace*)>
      evaluate_in{};
  /// `evaluate_in` if set, else `evaluate`.
  EvaluatorValue Evaluate(const Design& d, const EvaluatorSettings& s, GridWorkspace* ws) const {
    return evaluate_in ? evaluate_in(d, s, ws) : evaluate(d, s);
  }
  /// The per-point form, for evaluators that are a worst over the uncertainty grid (empty
  /// otherwise): what the critical-set driver needs of an objective.
  GridEvaluator grid{};
};

/// A set of evaluators by name.
class EvaluatorRegistry {
 public:
  /// Adds one; throws InputError if the name is taken or empty or `evaluate` is empty.
  void Add(EvaluatorInfo info);
  /// The evaluator called `name`, or nullptr.
  const EvaluatorInfo* Find(const std::string& name) const;
  /// The evaluator called `name`; throws InputError listing the known names if there is none.
  const EvaluatorInfo& Get(const std::string& name) const;
  /// Every name, in registration order.
  std::vector<std::string> Names() const;

 private:
  std::vector<EvaluatorInfo> evaluators_;
};

/// The evaluators of this library:
///  - shaft_mass_kg: Σ ρ A L of the rotating tubes [kg];
///  - torsional_buckling_safety_factor: min over rotating tube segments of the governing
///    buckling torque (shell or Greenhill, section/torsional_buckling.h, the segment's own
///    length between supports) over design_torque_N_m [-];
///  - first_bending_frequency_Hz, first_torsion_frequency_Hz: the lowest undamped mode whose
///    kinetic energy is mostly lateral (resp. torsional), of the structure at δT = 0 with the
///    AMBs as their PD-equivalent bearings [Hz];
///  - levitation_margin: min over AMBs of k_i k_p / k_x (> 1 levitates, thesis Eq. 2.72) [-];
///  - amb_placement_clearance_m: AmbPlacementClearance [m] (≥ 0 respects the limits);
///  - min_lateral_damping_ratio: min over the temperature axis of the damping ratio of the
///    closed loop's lateral modes below damping_max_frequency_Hz, from the full FE closed loop
///    under the design's PID chain at speed_rad_s (control::AssembleClosedLoop) [-];
///  - closed_loop_spectral_abscissa_per_s: max over the temperature axis of max Re λ of that
///    closed loop [1/s] (< 0: stable levitation);
///  - robust_stability_index: S of Eq. 4.29, the weighted stable fraction of the uncertainty box
///    (settings.robust, temperature axis included by trapezoid weights), from the Floquet
///    multipliers of the periodic AMB–NCV closed loop (robust::NcvAmbDriveline of NcvSpecAt at
///    each δT, under the design's PID chain on every AMB) [-];
///  - worst_floquet_exponent_per_s: the largest max Re λ over the same box [1/s] (< 0: robustly
///    stable; the smooth margin of the Configuration I optimisation). A grid evaluator
///    (EvaluatorInfo::grid): its points are (refined speed, kinematic case, temperature index),
///    and its workspace keeps the reduced models of a structure while only controller
///    variables change;
///  - ncv_levitation_ratio, ncv_min_bending_damping_ratio, ncv_peak_sensitivity: the nominal
///    criteria of the thesis's reduced model (the Floquet evaluators' robust::NcvAmbDriveline,
///    as the Configuration I PID study judges a design): k_p over the closed-loop levitation
///    limit (control::FindLevitationLimit; S = 0 below it, thesis Ch. 4.4.1), the smallest
///    damping ratio of the underdamped bending modes at Ω = 0 (robust::NominalModalSummary; 1
///    when every bending mode is overdamped), and the largest ISO 14839-3 sensitivity of any
///    axis at the sensitivity speeds, the maximum of the log-spaced grid (not refined: the PID
///    study's criterion); worst over the temperature axis. They need the NCV chain; their
///    workspace form (EvaluatorInfo::evaluate_in) shares the Floquet evaluator's models;
///  - ncv_max_amb_current_ratio, ncv_max_amb_force_ratio, ncv_min_frequency_separation: the
///    PID study's other nominal criteria on the same reduced model — the peak synchronous
///    current and force at the reference imbalance (`imbalance`) over their limits, on the
///    model's static-corrected twin (one correction mode per AMB axis), swept over
///    imbalance_sweep's speeds or, when it has none, the box's speeds (robust::
///    EvaluateAmbImbalance; fails without a steady state), and the smallest separation of the
///    nominal modes from the running-speed orders (robust::EvaluateFrequencyPlacement with
///    frequency_placement; kNoModeSeparation when no mode is near a line); worst over the
///    temperature axis.
///  Both need the driveline's NCV couplings; each evaluates the whole box (points in sequence:
///  a driver's parallelism is over its starts); through a design problem's evaluator the box is
///  evaluated once per design for both (GridWorkspace::design);
///  - avc_robust_convergence: σ of Eq. 4.33, the largest MHAVC convergence metric ρ(Λ) over the
///    box under the design's AVC weights (robust::EvaluateAvcOverBox; < 1: the MHAVC converges
///    everywhere; fails where a point has no steady state) [-];
///  - avc_worst_rms_vibration_m, avc_worst_rms_current_A, avc_worst_peak_current_A: the worst
///    converged overall RMS vibration, RMS and peak control current over the box (Eq.
///    4.34–4.35; meaningful where σ < 1) [m], [A], [A]; avc_worst_peak_force_ratio: the
///    worst converged peak AMB force F = k_x x_b + k_i i along a control axis over that AMB's
///    peak force capacity [-]; avc_worst_peak_coil_voltage_V, avc_worst_peak_slew_rate_A_per_s,
///    avc_worst_peak_coil_power_W: the worst converged coil voltage, control-current slew rate
///    and instantaneous coil power over the box (robust::CoilDrive with each AMB's stated coil
///    and amplifier data, control::AmbCoilOptions) [V], [A/s], [W], and
///    avc_worst_amplifier_limit_ratio the largest of the three over its AMB's limit [-] (≤ 1:
///    within the amplifier's limits). Each evaluates the box; through a design problem's
///    evaluator, once per design for all of them. With settings.avc_time_domain enabled, each
///    (but σ) is the simulated level at the box's worst point(s) instead
///    (AvcTimeDomainSettings), a simulated point shared by the evaluators of one design.
///  - misalignment_max_static_current_A, misalignment_max_coil_plane_offset_m,
///    misalignment_max_amb_curvature_per_m, misalignment_max_surface_strain: the static state of
///    the shaft bent through its AMBs by the settings' static misalignment (thesis Fig. 8.1;
///    robust::SolveStaticAlignment on the FE model at δT = 0, sensor planes held at the
///    stators by integral action): the largest static control current of any control axis [A],
///    the largest rotor–stator offset at a coil plane that the non-collocated sensors do not
///    see [m], the largest shaft curvature at an AMB [1/m], and the largest surface bending
///    strain κ r_o anywhere on the rotating shaft [-] (compare with the laminate's allowable);
///    misalignment_max_ply_strain_ratio: over the laminated rotating tubes, the worst ply strain
///    ratio at the tube's largest curvature (material::WorstPlyStrain with the material's
///    ply_strain_allowables: ply-axis strains over the maximum-strain allowables) [-] (≤ 1:
///    within them; fails for a driveline without a laminated tube).
EvaluatorRegistry BuiltinEvaluators();

/// The AMBs of `driveline` seen as linear bearings at their actuator planes: the collocated PD
/// equivalent k = k_i k_p − k_x, c = k_i k_d (thesis Eq. 2.72–2.73), leaving out the
/// integrator, filters, amplifier, delay and sensor offset. Throws InputError naming the AMB if
/// k_i k_p ≤ k_x (no levitation).
std::vector<model::BearingSpec> PdEquivalentBearings(const std::vector<robust::AmbSite>& ambs,
                                                     const control::AxisControllerOptions& chain);
/// The same with one chain per AMB (in order).
std::vector<model::BearingSpec> PdEquivalentBearings(
    const std::vector<robust::AmbSite>& ambs,
    const std::vector<control::AxisControllerOptions>& chains);

}  // namespace design::parametric
