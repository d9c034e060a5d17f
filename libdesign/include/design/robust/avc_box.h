#pragma once
// MHAVC robust convergence and converged performance over a box of operating conditions
// (thesis Eq. 4.33–4.35, Figs. 4.4–4.8): at every point of the box the forced periodic loop by
// harmonic balance (robust/harmonic_response.h) under the imbalance and the misalignment/torque
// forcing; the MHAVC estimate T̂ is the nominal loop (no torque, no misalignment) at the point's
// speed, computed once per speed; every weight of the options is judged on the same responses
// (a w_eff sweep costs one harmonic balance per point).
//
//   σ(w) = max over the box of ρ(Λ(w))      (Eq. 4.33; σ < 1: robust convergence)
//
// and the worst converged RMS and peak vibration and control current over the box (Eq.
// 4.34–4.35), next to the PID-only levels. A point without a steady state (the PID loop unstable
// there) makes σ infinite and is counted: the MHAVC has nothing to converge to.

#include <limits>
#include <string>
#include <vector>

#include "design/analysis/synchronous_excitation.h"
#include "design/parallel/executor.h"
#include "design/robust/coil_drive.h"
#include "design/robust/harmonic_response.h"
#include "design/robust/robust_stability.h"

namespace design::robust {

/// Which loop the MHAVC's estimate T̂ is taken from (Eq. 4.30; the thesis's text and equation
/// disagree, so both readings are offered).
enum class AvcEstimate {
  /// The loop at the point's speed without torque and misalignment (the equation as read).
  kNominalAtSpeed,
  /// The plant at standstill (no gyroscopic or rotating-frame damping terms, no torque, no
  /// misalignment), its harmonics taken at the point's speed: the text's "[Ω0 = 0, T_L = 0,
  /// θ = 0]" read literally.
  kStandstillPlant,
};

/// Name of an estimate as written in study files ("nominal_at_speed", "standstill_plant").
const char* ToString(AvcEstimate estimate);

/// What EvaluateAvcOverBox computes.
struct AvcBoxOptions {
  HarmonicResponseOptions harmonic{};                   ///< n_h, truncation, stability check
  std::vector<AvcWeights> weights{AvcWeights{}};        ///< judged on the same responses, ≥ 1
  AvcEstimate estimate{AvcEstimate::kStandstillPlant};  ///< the text's reading by default
  bool IsValid(std::string* error) const;
};

/// The harmonic responses the MHAVC estimate T̂ is taken from, per `options.estimate`, at every
/// (speed, temperature) of `box` (speeds > 0) under the imbalance force at that speed: index
/// t · speeds + s (EstimateIndex), in parallel. The aligned kinematics are computed once.
std::vector<HarmonicResponse> EstimateResponses(const NcvAmbDriveline& driveline,
                                                const control::AmbFeedback& feedback,
                                                const analysis::SynchronousExcitation& imbalance,
                                                const OperatingBox& box,
                                                const AvcBoxOptions& options,
                                                const parallel::Parallelism& parallelism = {});

/// The EstimateResponses index of point `index` of `box` (its speed and temperature).
std::size_t EstimateIndex(const OperatingBox& box, std::size_t index);

/// The levels the avc_* evaluators report of one converged state (AvcPoint's, per weight): of
/// stacked harmonics Y [m], I [A], F [N] and the coil-plane displacement X [m] (Eq. 4.18 order,
/// n_h harmonics).
struct AvcLevelSet {
  SteadyStateLevels vibration{};    ///< of Y [m]
  SteadyStateLevels current{};      ///< of I [A]
  SteadyStateLevels force_ratio{};  ///< of F over each axis's peak force capacity [-]
  CoilDriveLevels coil_drive{};     ///< of I and X (robust/coil_drive.h)
};

/// The levels of Y, I, F, X on the axes of `actual` (its n_h, capacities, AMB coil data, speed),
/// as EvaluateAvcPoint forms them (and the time-domain runs, avc_simulation_case.h).
AvcLevelSet ConvergedLevels(const HarmonicResponse& actual, const Eigen::VectorXd& Y,
                            const Eigen::VectorXd& I, const Eigen::VectorXd& F,
                            const Eigen::VectorXd& X);

/// One operating point.
struct AvcPoint {
  DrivelineOperatingPoint point{};
  bool steady{false};        ///< a steady state exists (stable PID loop, nonsingular balance)
  std::string message;       ///< why not, when !steady
  int balance_harmonics{0};  ///< the state truncation used
  bool truncation_converged{false};
  SteadyStateLevels pid_vibration{};  ///< PID alone (Y_d) [m]
  SteadyStateLevels pid_current{};    ///< PID alone (I_d) [A]
  /// PID alone: the AMB forces over each axis's peak force capacity (F_d / capacity) [-].
  SteadyStateLevels pid_force_ratio{};
  /// Per weight: ρ(Λ), and the converged levels (meaningful where ρ < 1).
  std::vector<double> spectral_radius{};
  std::vector<SteadyStateLevels> vibration{}, current{};
  std::vector<SteadyStateLevels> force_ratio{};  ///< per weight: F_c / capacity [-]
  /// What the control current and the rotor's motion at the coil planes ask of the coils and
  /// amplifiers (robust/coil_drive.h, the motional voltage included): PID alone, and per weight
  /// the converged MHAVC.
  CoilDriveLevels pid_coil_drive{};
  std::vector<CoilDriveLevels> coil_drive{};
};

/// The box.
struct AvcBoxResult {
  std::vector<AvcPoint> points{};  ///< in box order
  std::size_t unsteady_points{0};  ///< points without a steady state
  /// Per weight: σ (+inf if a point has no steady state) and the worst overall RMS and peak of
  /// the converged vibration [m] and current [A] over the steady points.
  std::vector<double> sigma{};
  std::vector<double> worst_rms_vibration_m{}, worst_peak_vibration_m{};
  std::vector<double> worst_rms_current_A{}, worst_peak_current_A{};
  std::vector<double> worst_peak_force_ratio{};  ///< peak AMB force / capacity [-]
  /// Per weight: the worst coil drive over the steady points (CoilDriveLevels' overall values):
  /// slew rate [A/s], coil voltage [V], coil power [W] and the largest ratio to the limits [-].
  std::vector<double> worst_peak_slew_rate_A_s{}, worst_peak_coil_voltage_V{};
  std::vector<double> worst_peak_coil_power_W{}, worst_amplifier_limit_ratio{};
  /// Per weight: the worst motional share of the coil voltage, max |c dx/dt| [V].
  std::vector<double> worst_peak_motional_voltage_V{};
  /// The same for PID alone (no MHAVC).
  double pid_worst_rms_vibration_m{0.0}, pid_worst_peak_vibration_m{0.0};
  double pid_worst_rms_current_A{0.0}, pid_worst_peak_current_A{0.0};
  double pid_worst_peak_force_ratio{0.0};
  double pid_worst_peak_slew_rate_A_s{0.0}, pid_worst_peak_coil_voltage_V{0.0};
  double pid_worst_peak_coil_power_W{0.0}, pid_worst_amplifier_limit_ratio{0.0};
  double pid_worst_peak_motional_voltage_V{0.0};
};

/// One point: the loop `actual` under the MHAVC built on `estimate` (its T̂), for every weight
/// (the levels of AnalyzeAvc's converged state). A point where either has no steady state is
/// returned with steady = false and the reason. Throws InputError for invalid weights.
AvcPoint EvaluateAvcPoint(const HarmonicResponse& actual, const HarmonicResponse& estimate,
                          const std::vector<AvcWeights>& weights);

/// Point `index` of the box of `kinematics`: its loop under `imbalance` (and, per the options,
/// the NCV forcing) against `estimate` (EstimateResponses at EstimateIndex(box, index)).
AvcPoint EvaluateAvcBoxPoint(const NcvAmbDriveline& driveline,
                             const OperatingBoxKinematics& kinematics, std::size_t index,
                             const control::AmbFeedback& feedback,
                             const analysis::SynchronousExcitation& imbalance,
                             const HarmonicResponse& estimate, const AvcBoxOptions& options);

/// σ and the worst levels over `points` (any order; only each level's overall values are read)
/// for `num_weights` weights.
AvcBoxResult SummarizeAvc(std::vector<AvcPoint> points, std::size_t num_weights);

/// Evaluates the box of `kinematics` (speeds > 0) under `feedback`, driven by `imbalance`
/// (ReferenceExcitation, say) and, per the options, by F_Δ + F_Γ; points in parallel, results
/// independent of the thread count. Throws InputError for invalid options or a zero speed.
AvcBoxResult EvaluateAvcOverBox(const NcvAmbDriveline& driveline,
                                const OperatingBoxKinematics& kinematics,
                                const control::AmbFeedback& feedback,
                                const analysis::SynchronousExcitation& imbalance,
                                const AvcBoxOptions& options,
                                const parallel::Parallelism& parallelism = {});

}  // namespace design::robust
