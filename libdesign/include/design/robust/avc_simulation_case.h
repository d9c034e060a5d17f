#pragma once
// One time-domain simulation case of an AMB–NCV driveline under PID + sampled MHAVC, composed
// from the driveline model (what the `avc_simulation` study runs; thesis Figs. 4.18–4.21):
//
//   operating point ──▶ plant, imbalance force, forced loop (harmonic_response.h)
//   MHAVC estimate T̂ ──▶ the loop at the point's speed per AvcEstimate (avc_box.h)
//   quasi-steady prediction ──▶ ρ(Λ), U_c, Y_c, I_c with and without the zero-order hold
//   simulation ──▶ AvcSimulation (avc_simulation.h), started at rest or on the PID orbit
//
// and the post-processing of a finished run: the harmonics of y and i at one AMB over a
// moving window (Figs. 4.20–4.21: magnitude and phase per harmonic against time); and the
// converged MHAVC state measured in the time domain (SimulateConvergedAvc: the time-domain check
// of the avc_* evaluators, parametric/evaluators.h).

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_box.h"
#include "design/robust/avc_simulation.h"
#include "design/robust/coil_drive.h"

namespace design::robust {

/// What is simulated.
struct AvcSimulationCase {
  /// The operating point (speed > 0). With a speed schedule in `simulation`: the reference
  /// speed of the run-up loop, which must then be aligned and untorqued.
  DrivelineOperatingPoint point{};
  ReferenceImbalance imbalance{};                       ///< Eq. 4.5 imbalance
  int num_harmonics{4};                                 ///< n_h of the MHAVC (thesis: 4), ≥ 1
  AvcEstimate estimate{AvcEstimate::kStandstillPlant};  ///< where T̂ comes from
  AvcSimulationOptions simulation{};
  /// Start on the periodic orbit of the PID loop (PeriodicOrbitStart) instead of at rest.
  bool start_on_orbit{false};
  HarmonicResponseOptions harmonic{};  ///< of the prediction and of T̂ (n_h overwritten)
  /// A run-up's T̂ is scheduled: the estimate at this many speeds evenly over the schedule's
  /// range, the nearest used at each update (≥ 2).
  int estimate_speeds{16};
  bool IsValid(std::string* error) const;
};

/// A prepared case: the simulation and the quasi-steady prediction it is compared with.
struct PreparedAvcSimulation {
  std::optional<AvcSimulation> simulation;
  HarmonicResponse actual;    ///< the loop at the point (constant speed only)
  HarmonicResponse estimate;  ///< the loop T̂ comes from
  /// The MHAVC's converged state as the harmonic balance predicts it: for the sampled input
  /// (WithZeroOrderHold) and for a continuous one (the avc study's) — both when a steady
  /// state exists (constant speed, stable PID loop).
  std::optional<AvcSteadyState> predicted, predicted_continuous;
  Eigen::VectorXd initial_state;  ///< x(0)
};

/// Builds the case. Throws InputError for invalid input, an unstable PID loop at the point
/// (no steady state: the simulation would only show the divergence the Floquet check already
/// predicts), or a run-up of a misaligned or torqued driveline.
PreparedAvcSimulation PrepareAvcSimulation(const NcvAmbDriveline& driveline,
                                           const control::AmbFeedback& feedback,
                                           const AvcSimulationCase& c);

/// The converged MHAVC state of a constant-speed case measured in its time-domain simulation.
///
/// The run: PrepareAvcSimulation's, from its initial state (on the PID orbit with
/// start_on_orbit), to the end of c.simulation.duration_s. The final window is the last
/// estimator window of the run (AvcSimulation::estimator_window_s, the N_p whole revolutions
/// before the end, where the MHAVC's estimator would take its next Ŷ); the last update must lie
/// before it, so the window sees one held input U_N. Over it the sine/cosine coefficients of the
/// sensor displacement y, the applied coil control current i, the AMB force F = k_x x_b +
/// k_i i and the coil-plane displacement x_b along each control axis (x_b from the
/// actuator-plane orbit) are taken by
/// HarmonicCoefficientEstimator (harmonics 0..n_h, noise-free y) — the held part of the current,
/// D_iu u (a staircase), integrated exactly over each sample instead, since its samples at the
/// start of each step would miss the hold's half-sample delay (with saturation the clipped
/// current is split the same way, an approximation): `simulated` holds their levels. These are the
/// n_h-harmonic projections of the sampled loop's periodic response, the quantities the harmonic
/// balance computes; `peak_sampled_current_A` is the raw max |i| over the window's samples (every
/// harmonic, the hold's steps).
///
/// Converged: the last update's input step |U_N − U_{N−1}| / |U_N| and the change of the
/// displacement harmonics from the last update's window (under U_{N−1}) to the final one,
/// relative to the PID-alone window's (the first update's Ŷ_0), |Ŷ_final − Ŷ_{N−1}| / |Ŷ_0|
/// (harmonics 1..n_h), are both ≤ `tolerance`. The MHAVC converges
/// geometrically at ρ(Λ) per update, so the step is ~(1 − ρ) × the remaining error.
///
/// The prediction beside it: the harmonic balance of the same loop with the MHAVC input held
/// over each sample (WithZeroOrderHold: what the sampled loop should converge to) and the
/// continuous one (what robust::EvaluateAvcOverBox and the avc_* evaluators compute). They
/// differ by the hold's half-sample delay and droop at kΩ (ZeroOrderHoldMap).
struct SimulatedAvcState {
  bool converged{false};
  std::string message;  ///< why not converged, or the summary
  int updates{0};       ///< MHAVC updates done
  double input_change{std::numeric_limits<double>::quiet_NaN()};   ///< see above [-]
  double window_change{std::numeric_limits<double>::quiet_NaN()};  ///< see above [-]
  double final_window_s{0.0};                                      ///< its length [s]
  Eigen::VectorXd Y, I, F, X;  ///< the final window's stacked harmonics [m], [A], [N], [m]
  AvcLevelSet simulated{};     ///< of Y, I, F, X
  double peak_sampled_current_A{0.0};
  /// PID alone (Y_d, I_d, F_d, X_d of the same balance): the scale of what the MHAVC removes,
  /// against which a nearly cancelled level's sampling error is small.
  AvcLevelSet pid_alone{};
  AvcLevelSet predicted{};                 ///< harmonic balance with the hold
  AvcLevelSet predicted_continuous{};      ///< harmonic balance of the continuous input
  double spectral_radius{0.0};             ///< ρ(Λ) with the hold
  double spectral_radius_continuous{0.0};  ///< ρ(Λ) without
};

/// Runs case `c` (constant speed, c.simulation.avc, at least 2 updates, the last before the
/// final window) and measures its converged state (SimulatedAvcState). Memory: the history is
/// kept for the final window only. Throws InputError for such a case's absence of conditions,
/// or whatever PrepareAvcSimulation / AdvanceAvcSimulation throw; an unconverged run is
/// returned with converged = false and the reason.
SimulatedAvcState SimulateConvergedAvc(const NcvAmbDriveline& driveline,
                                       const control::AmbFeedback& feedback,
                                       const AvcSimulationCase& c, double tolerance);

/// Harmonic magnitude and phase of channels over a moving window of the kept history.
struct HarmonicTrack {
  std::vector<double> time_s;              ///< end of each window
  std::vector<Eigen::MatrixXd> magnitude;  ///< per window: channels × n_h, |y_k| [unit of y]
  std::vector<Eigen::MatrixXd> phase_rad;  ///< per window: channels × n_h, arg(y_ck − i y_sk)
};

/// Sine/cosine coefficients of `series` (rows of the history: displacement or current, channels
/// `channels`) over windows of `revolutions` revolutions ending every `every_revolutions`,
/// by HarmonicCoefficientEstimator on the kept samples (their spacing from the history's
/// times, the angle from ∫Ω). Requires a history kept at every sample or a regular spacing.
HarmonicTrack TrackHarmonics(const AvcTimeHistory& history,
                             const std::vector<Eigen::VectorXd>& series,
                             const std::vector<int>& channels, int num_harmonics, int revolutions,
                             int every_revolutions);

}  // namespace design::robust
